// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Helpers the samples share: the method list and --methods, summaries of results, output files.
#ifndef FISHEYETRI_SAMPLES_SAMPLE_UTIL_HPP
#define FISHEYETRI_SAMPLES_SAMPLE_UTIL_HPP

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "opencv2/fisheyetri.hpp"

#ifndef FISHEYETRI_DATA_DIR
#define FISHEYETRI_DATA_DIR "data"
#endif

namespace fisheyetri_samples {

namespace ft = cv::fisheyetri;

struct NamedMethod {
    std::string name;  // as printed and as given to --methods (any case)
    int code;          // a TriangulationMethod
};

// Every method the library may offer, in the order the samples print them; a new method is one line.
inline const std::vector<NamedMethod>& allMethods() {
    static const std::vector<NamedMethod> methods{
        {"LOCAL", ft::METHOD_LOCAL},
        {"ALGEBRAIC", ft::METHOD_ALGEBRAIC},
        {"SDP", ft::METHOD_SDP},
        {"AUTO", ft::METHOD_AUTO},
    };
    return methods;
}

// "LOCAL, ALGEBRAIC, SDP, AUTO": for help texts and error messages.
inline std::string methodNames() {
    std::string s;
    for (const NamedMethod& m : allMethods()) s += (s.empty() ? "" : ", ") + m.name;
    return s;
}

// Whether this build runs `method`: a probe triangulation of two views succeeds.
inline bool methodAvailable(int method) {
    ft::TriangulationParams p;
    p.method = method;
    try {
        const ft::Camera a(cv::Matx33d::eye(), cv::noArray(), 0.5), b(cv::Matx33d::eye(), cv::noArray(), 0.5,
                                                                      cv::Vec3d(0, 0, 0), cv::Vec3d(-1, 0, 0));
        ft::triangulate({a, b}, std::vector<cv::Point2d>{{0.1, 0.0}, {-0.1, 0.0}}, p);
        return true;
    } catch (const cv::Exception&) {
        return false;
    }
}

// --methods: "all" (or empty) is every method available in this build; otherwise comma-separated
// names in any case (auto = METHOD_AUTO). Throws cv::Exception on an unknown or unavailable name.
inline std::vector<NamedMethod> parseMethods(const std::string& arg) {
    std::vector<NamedMethod> out;
    if (arg == "all" || arg.empty()) {
        for (const NamedMethod& m : allMethods())
            if (methodAvailable(m.code)) out.push_back(m);
        return out;
    }
    std::stringstream ss(arg);
    std::string name;
    while (std::getline(ss, name, ',')) {
        std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::toupper(c); });
        const auto it = std::find_if(allMethods().begin(), allMethods().end(),
                                     [&](const NamedMethod& m) { return m.name == name; });
        if (it == allMethods().end()) CV_Error(cv::Error::StsBadArg, "unknown method '" + name + "'");
        if (!methodAvailable(it->code))
            CV_Error(cv::Error::StsBadArg, "method '" + name + "' is not available in this build");
        out.push_back(*it);
    }
    return out;
}

// parseMethods for `program`'s --methods; false, with the reason on stderr, on a bad list.
inline bool parseMethodsArg(const char* program, const std::string& arg, std::vector<NamedMethod>& methods) {
    try {
        methods = parseMethods(arg);
        return true;
    } catch (const cv::Exception& e) {
        std::fprintf(stderr, "%s: %s (known: %s; all = every one available)\n", program, e.err.c_str(),
                     methodNames().c_str());
        return false;
    }
}

// The help line of --methods, default "all".
inline std::string methodsKey() {
    return "{methods   | all   | comma-separated methods (" + methodNames() + "); all = every one available}";
}

// The options every sample ends with: --csv and --json (`what`: "the results", "every cell").
inline std::string outputKeys(const char* what) {
    return cv::format("{csv       |       | write %s as CSV to this file}"
                      "{json      |       | write %s as JSON to this file}", what, what);
}

// True, once the help is printed, when --help was given.
inline bool helpPrinted(const cv::CommandLineParser& cli) {
    if (!cli.has("help")) return false;
    cli.printMessage();
    return true;
}

// ---- summaries

// Counts (or mean counts over trials) of TriangulationStatus codes.
template <class Count>
using StatusCounts = std::map<int, Count>;

// "OK 1331, DEGENERATE 2": the statuses that occurred, in code order.
template <class Count>
std::string statusText(const StatusCounts<Count>& counts) {
    std::string s;
    for (const auto& kv : counts)
        s += (s.empty() ? "" : ", ") + std::string(ft::statusToString(kv.first)) + " " +
             cv::format("%g", static_cast<double>(kv.second));
    return s;
}

// The CSV columns of every status, in this order (writeStatusColumns writes the values).
inline const char* statusCsvColumns() {
    return "ok,degenerate,behind_camera,outside_valid_region,not_certified,not_converged";
}

template <class Count>
void writeStatusColumns(std::ostream& os, const StatusCounts<Count>& counts) {
    const int codes[] = {ft::STATUS_OK,          ft::STATUS_DEGENERATE,   ft::STATUS_BEHIND_CAMERA,
                         ft::STATUS_OUTSIDE_VALID_REGION, ft::STATUS_NOT_CERTIFIED, ft::STATUS_NOT_CONVERGED};
    for (size_t i = 0; i < sizeof codes / sizeof codes[0]; ++i) {
        const auto it = counts.find(codes[i]);
        os << (i ? "," : "") << (it == counts.end() ? Count(0) : it->second);
    }
}

// "status_counts": {"OK": ..., ...} inside an open JSON object.
template <class Count>
void writeStatusJson(cv::FileStorage& json, const StatusCounts<Count>& counts) {
    json << "status_counts" << "{";
    for (const auto& kv : counts) json << ft::statusToString(kv.first) << kv.second;
    json << "}";
}

// The errors of one set of triangulations and their statuses.
struct ErrorSummary {
    std::vector<double> errors;  // one per triangulation with a finite point
    StatusCounts<int> statuses;
    int tried = 0;

    double mean() const {
        double s = 0;
        for (double e : errors) s += e;
        return errors.empty() ? std::nan("") : s / errors.size();
    }
    // The q-quantile (nearest rank); q = 1 is the maximum.
    double quantile(double q) const {
        if (errors.empty()) return std::nan("");
        std::vector<double> e = errors;
        const size_t k = std::min(e.size() - 1, static_cast<size_t>(q * (e.size() - 1) + 0.5));
        std::nth_element(e.begin(), e.begin() + k, e.end());
        return e[k];
    }
};

// ---- output files

// A JSON FileStorage at `path`, or a closed one when path is empty.
inline void openJson(cv::FileStorage& json, const std::string& path) {
    if (!path.empty()) json.open(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_JSON);
}

// Ends the top-level list a sample opened and closes the file.
inline void closeJsonList(cv::FileStorage& json) {
    if (!json.isOpened()) return;
    json << "]";
    json.release();
}

// Writes `text` to `path` (nothing for an empty path); false, with a message on stderr, on failure.
inline bool writeTextFile(const char* program, const std::string& path, const std::string& text) {
    if (path.empty()) return true;
    std::ofstream f(path);
    if (f << text) return true;
    std::fprintf(stderr, "%s: cannot write %s\n", program, path.c_str());
    return false;
}

}  // namespace fisheyetri_samples

#endif
