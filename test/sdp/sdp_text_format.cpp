// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Reader and writer of the plain text SDP format (see sdp_text_format.hpp).
#include "sdp_text_format.hpp"

#include <fstream>
#include <iomanip>
#include <istream>
#include <ostream>
#include <stdexcept>

namespace sdptext {

namespace sdp = cv::fisheyetri::sdp;

namespace {

void expectWord(std::istream& in, const char* word) {
    std::string w;
    if (!(in >> w) || w != word)
        throw std::runtime_error(std::string("sdp text: expected '") + word + "', got '" + w + "'");
}

template <class T>
T number(std::istream& in, const char* what) {
    T v;
    if (!(in >> v)) throw std::runtime_error(std::string("sdp text: cannot read ") + what);
    return v;
}

void readEntries(std::istream& in, std::vector<sdp::Entry>& out) {
    const int nnz = number<int>(in, "entry count");
    out.resize(nnz);
    for (sdp::Entry& e : out) {
        e.block = number<int>(in, "entry block");
        e.row = number<int>(in, "entry row");
        e.col = number<int>(in, "entry col");
        e.value = number<double>(in, "entry value");
    }
}

void writeEntries(std::ostream& out, const std::vector<sdp::Entry>& entries) {
    out << entries.size() << "\n";
    for (const sdp::Entry& e : entries)
        out << e.block << " " << e.row << " " << e.col << " " << e.value << "\n";
}

}  // namespace

sdp::Problem read(std::istream& in) {
    sdp::Problem pb;
    expectWord(in, "fisheyetri-sdp");
    if (number<int>(in, "format version") != 1)
        throw std::runtime_error("sdp text: unsupported format version");
    expectWord(in, "psd");
    pb.psdBlockSizes.resize(number<int>(in, "block count"));
    for (int& n : pb.psdBlockSizes) n = number<int>(in, "block size");
    expectWord(in, "lp");
    pb.lpSize = number<int>(in, "lp size");
    expectWord(in, "m");
    const int m = number<int>(in, "m");
    expectWord(in, "b");
    pb.b.resize(m);
    for (int k = 0; k < m; ++k) pb.b[k] = number<double>(in, "b");
    expectWord(in, "c");
    readEntries(in, pb.C);
    pb.A.resize(m);
    for (int k = 0; k < m; ++k) {
        expectWord(in, "a");
        if (number<int>(in, "constraint index") != k)
            throw std::runtime_error("sdp text: constraints must come in order 0..m-1");
        readEntries(in, pb.A[k]);
    }
    return pb;
}

void write(std::ostream& out, const sdp::Problem& pb) {
    out << std::setprecision(17);
    out << "fisheyetri-sdp 1\npsd " << pb.psdBlockSizes.size();
    for (int n : pb.psdBlockSizes) out << " " << n;
    out << "\nlp " << pb.lpSize << "\nm " << pb.numConstraints() << "\nb";
    for (int k = 0; k < pb.b.size(); ++k) out << " " << pb.b[k];
    out << "\nc ";
    writeEntries(out, pb.C);
    for (int k = 0; k < pb.numConstraints(); ++k) {
        out << "a " << k << " ";
        writeEntries(out, pb.A[k]);
    }
}

sdp::Problem readFile(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("sdp text: cannot open '" + path + "'");
    return read(in);
}

}  // namespace sdptext
