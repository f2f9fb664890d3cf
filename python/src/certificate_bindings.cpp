// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Bindings of certificate.hpp: Certificate (numpy attributes, keyword constructor, picklable),
// CertificateCheck and verifyCertificate; TriangulationResult.certificate (None when absent) and
// the batches' per-point lists (TriangulationBatch.certificates, ObservationBatch.certificates).
#include <string>
#include <utility>
#include <vector>

#include "convert.hpp"
#include "fields.hpp"

namespace fisheyetri_py {

namespace ft = cv::fisheyetri;
using ft::Certificate;

namespace {

/** The verdict of verifyCertificate(): valid, the recomputed bound and the reason of a rejection. */
struct CertificateCheck {
    bool valid = false;
    double lowerBound = 0.0;
    std::string reason;
};

// (n, 3) rows of a float64 array-like, as Vec3d.
std::vector<cv::Vec3d> rowsOf3(py::handle obj, const char* where, const char* name) {
    const DoubleArray a = asDoubleArray(obj, where, name);
    if (a.ndim() != 2 || a.shape(1) != 3) fail(where, std::string(name) + " must have shape (n, 3), got shape " + shapeString(a));
    std::vector<cv::Vec3d> out(static_cast<size_t>(a.shape(0)));
    for (size_t i = 0; i < out.size(); ++i) out[i] = cv::Vec3d(a.data()[3 * i], a.data()[3 * i + 1], a.data()[3 * i + 2]);
    return out;
}

std::vector<double> doublesOf(py::handle obj, int ndim, const char* where, const char* name) {
    const DoubleArray a = asDoubleArray(obj, where, name);
    // Empty in any shape is empty (kinds 2 and 5 have no l): a pickled (0, 0) array comes back as [],
    // and JSON writes it as [], which reads back as shape (0,).
    if (a.size() == 0) return {};
    if (a.ndim() != ndim || (ndim == 2 && a.shape(0) != a.shape(1)))
        fail(where, std::string(name) + (ndim == 1 ? " must have shape (n,)" : " must have shape (n, n)") + ", got shape " +
                        shapeString(a));
    return std::vector<double>(a.data(), a.data() + a.size());
}

py::array_t<double> rowsArray(const std::vector<cv::Vec3d>& v) {
    std::vector<double> flat;
    flat.reserve(3 * v.size());
    for (const cv::Vec3d& x : v) flat.insert(flat.end(), x.val, x.val + 3);
    return doubleArray({static_cast<py::ssize_t>(v.size()), 3}, flat.data());
}

py::array_t<double> lArray(const Certificate& c) {
    const auto n = static_cast<py::ssize_t>(c.mu.size());
    if (static_cast<size_t>(n) * static_cast<size_t>(n) != c.l.size())  // malformed on purpose: as stored
        return doubleArray({static_cast<py::ssize_t>(c.l.size())}, c.l.data());
    return doubleArray({n, n}, c.l.data());
}

// One setter per field, shared by the attributes, the constructor and the pickle state.
void setCertificateField(Certificate& c, const std::string& name, py::handle v, const char* where) {
    if (name == "kind") c.kind = asInt(v, where, "kind");
    else if (name == "centers") c.centers = rowsOf3(v, where, "centers");
    else if (name == "bearings") c.bearings = rowsOf3(v, where, "bearings");
    else if (name == "point") {
        const std::vector<double> p = vectorOf(v, 3, where, "point");
        c.point = cv::Vec3d(p[0], p[1], p[2]);
    } else if (name == "mu") c.mu = doublesOf(v, 1, where, "mu");
    else if (name == "l") c.l = doublesOf(v, 2, where, "l");
    else if (name == "tau") c.tau = asDouble(v, where, "tau");
    else if (name == "lowerBound") c.lowerBound = asDouble(v, where, "lowerBound");
    else if (name == "proof") c.proof = doublesOf(v, 1, where, "proof");
    else fail(where, "unknown field '" + name + "' (the fields are: kind, centers, bearings, point, mu, l, tau, lowerBound, proof)");
}

const char* const kFields[] = {"kind", "centers", "bearings", "point", "mu", "l", "tau", "lowerBound", "proof"};

py::object fieldOf(const Certificate& c, const std::string& name) {
    if (name == "kind") return py::int_(c.kind);
    if (name == "centers") return rowsArray(c.centers);
    if (name == "bearings") return rowsArray(c.bearings);
    if (name == "point") return vec3Array(c.point);
    if (name == "mu") return doubleArray({static_cast<py::ssize_t>(c.mu.size())}, c.mu.data());
    if (name == "l") return lArray(c);
    if (name == "tau") return py::float_(c.tau);
    if (name == "proof") return doubleArray({static_cast<py::ssize_t>(c.proof.size())}, c.proof.data());
    return py::float_(c.lowerBound);
}

CertificateCheck check(const Certificate& c) {
    CertificateCheck v;
    {
        py::gil_scoped_release release;
        v.valid = ft::verifyCertificate(c, &v.lowerBound, &v.reason);
    }
    return v;
}

}  // namespace

py::object certificateState(const Certificate& c) {
    py::dict fields;
    for (const char* name : kFields) {
        py::object v = fieldOf(c, name);
        fields[name] = py::isinstance<py::array>(v) ? v.attr("tolist")() : v;  // plain lists: exact doubles
    }
    py::dict state;
    state["version"] = kStateVersion;
    state["fields"] = fields;
    return std::move(state);
}

Certificate certificateFromState(py::handle state, const char* where) {
    if (!py::isinstance<py::dict>(state)) fail(where, "a certificate state must be a dict");
    const py::dict d = py::reinterpret_borrow<py::dict>(state);
    if (!d.contains("version") || !d.contains("fields")) fail(where, "a certificate state must have the keys 'version' and 'fields'");
    const int version = asInt(d["version"], where, "version");
    if (version != kStateVersion)
        fail(where, "certificate state version " + std::to_string(version) + " is not supported (this fisheyetri reads version " +
                        std::to_string(kStateVersion) + ")");
    if (!py::isinstance<py::dict>(d["fields"])) fail(where, "state['fields'] must be a dict");
    Certificate c;
    for (const auto& item : py::reinterpret_borrow<py::dict>(d["fields"]))
        setCertificateField(c, py::str(item.first), item.second, where);
    return c;
}

py::object certificateOrNone(const Certificate& c) { return c.kind == 0 ? py::none() : py::cast(c); }

void bindCertificate(py::module_& m) {
    m.attr("CERTIFICATE_WEIGHTED") = ft::CERTIFICATE_WEIGHTED;  // Certificate.kind of the weighted multipliers
    m.attr("CERTIFICATE_SDP") = ft::CERTIFICATE_SDP;                      // Certificate.kind of the SDP step
    m.attr("CERTIFICATE_INVERSE_DEPTH") = ft::CERTIFICATE_INVERSE_DEPTH;  // Certificate.kind of the inverse-depth certificate
    py::class_<Certificate> cls(
        m, "Certificate",
        "An exported optimality certificate (TriangulationParams.exportCertificates; C++ cv::fisheyetri::Certificate,\n"
        "whose header, opencv2/fisheyetri/certificate.hpp, states the inequalities; doc/certificates.md).\n\n"
        "kind (1 or 2: the certifiedBy it proves; 3 = CERTIFICATE_SDP: the SDP step; 4 = CERTIFICATE_WEIGHTED:\n"
        "certificate 1 with the baseline-weighted multipliers; 5 = CERTIFICATE_INVERSE_DEPTH: the inverse-depth certificate), centers (n, 3), bearings (n, 3)\n"
        "unit, point (3,), mu (n,), l (n, n) symmetric with a zero diagonal, tau (kinds 1 and 4), lowerBound (the\n"
        "bound on f = mean(1 - cos) it proves), proof (kind 5),\n"
        "all in the world frame of the call. Attributes return copies and may be set (to build or tamper\n"
        "with one); verifyCertificate() re-checks it. Picklable; == compares every field.");
    cls.def(py::init([](const py::kwargs& kwargs) {
                Certificate c;
                for (const auto& item : kwargs) setCertificateField(c, py::str(item.first), item.second, "Certificate");
                return c;
            }),
            "Certificate(**fields: Any) -> None\n\n"
            "A certificate from keyword fields (kind, centers, bearings, point, mu, l, tau, lowerBound, proof); the\n"
            "others keep their defaults (kind 0, empty arrays, point NaN, tau 0, lowerBound -inf).");
    const struct {
        const char* name;
        const char* type;
        const char* doc;
    } attributes[] = {
        {"kind", "int", "1: the Lagrangian certificate, 2: the convexity region (the TriangulationResult.certifiedBy it proves), 3 (CERTIFICATE_SDP): the SDP step (certifiedBy 3), 4 (CERTIFICATE_WEIGHTED): the Lagrangian certificate with the baseline-weighted multipliers (certifiedBy 1), 5 (CERTIFICATE_INVERSE_DEPTH): the inverse-depth certificate (certifiedBy 2); 0 none"},
        {"centers", "ndarray (n, 3) float64", "the ray origins c_i, world frame"},
        {"bearings", "ndarray (n, 3) float64", "the unit bearings w_i the solve used, world frame"},
        {"point", "ndarray (3,) float64", "the certified point x, world frame"},
        {"mu", "ndarray (n,) float64", "the multipliers mu_i = cos theta_i(x) - 1 (kinds 1 and 4; kind 2: empty)"},
        {"l", "ndarray (n, n) float64", "the multipliers l_ij of the coplanarity constraints (symmetric, zero diagonal; kinds 1 and 4; kind 2: empty)"},
        {"tau", "float", "a proven lower bound of lambda_min(L) (kinds 1 and 4; kind 2: 0)"},
        {"lowerBound", "float", "the bound on f = mean(1 - cos theta_i) over every point that it proves"},
        {"proof", "ndarray (m,) float64", "kind 5 (the inverse-depth certificate): the proof's numbers in the layout of certificate.hpp; else empty"},
    };
    for (const auto& a : attributes) {
        const std::string name = a.name;
        cls.def_property(
            a.name, [name](const Certificate& c) { return fieldOf(c, name); },
            [name](Certificate& c, py::handle v) { setCertificateField(c, name, v, "Certificate"); },
            (name + " -> " + a.type + ": " + a.doc + ".").c_str());
    }
    cls.def("__eq__",
            [](const Certificate& a, py::handle other) {
                if (!py::isinstance<Certificate>(other)) return false;
                const Certificate& b = other.cast<const Certificate&>();
                const auto same = [](double x, double y) { return x == y || (x != x && y != y); };
                bool eq = a.kind == b.kind && a.centers == b.centers && a.bearings == b.bearings && a.mu == b.mu && a.l == b.l &&
                          same(a.tau, b.tau) && same(a.lowerBound, b.lowerBound) && a.proof == b.proof;
                for (int k = 0; k < 3; ++k) eq = eq && same(a.point[k], b.point[k]);
                return eq;
            },
            py::arg("other"), "__eq__(self, other: object) -> bool")
        .def("__repr__",
             [](const Certificate& c) {
                 return "fisheyetri.Certificate(kind=" + std::to_string(c.kind) + ", views=" + std::to_string(c.centers.size()) +
                        ", lowerBound=" + std::string(py::repr(py::float_(c.lowerBound))) + ")";
             })
        .def(py::pickle([](const Certificate& c) { return certificateState(c); },
                        [](const py::object& s) { return certificateFromState(s, "Certificate.__setstate__"); }));
    cls.attr("__hash__") = py::none();

    py::class_<CertificateCheck>(
        m, "CertificateCheck",
        "The verdict of verifyCertificate(): truthy when the certificate is valid; valid, lowerBound, reason.")
        .def_property_readonly("valid", [](const CertificateCheck& v) { return v.valid; },
                               "valid -> bool: the certificate proves its lowerBound.")
        .def_property_readonly("lowerBound", [](const CertificateCheck& v) { return v.lowerBound; },
                               "lowerBound -> float: the bound recomputed from the certificate's data in the library's "
                               "rigorous arithmetic (-inf when none follows).")
        .def_property_readonly("reason", [](const CertificateCheck& v) { return v.reason; },
                               "reason -> str: '' when valid, else the first check that failed.")
        .def("__bool__", [](const CertificateCheck& v) { return v.valid; }, "__bool__(self) -> bool")
        .def("__repr__", [](const CertificateCheck& v) {
            return "fisheyetri.CertificateCheck(valid=" + std::string(v.valid ? "True" : "False") +
                   ", lowerBound=" + std::string(py::repr(py::float_(v.lowerBound))) +
                   (v.valid ? std::string() : ", reason=" + std::string(py::repr(py::str(v.reason)))) + ")";
        });

    m.def("verifyCertificate", [](const Certificate& c) { return check(c); }, py::arg("certificate"),
          "verifyCertificate(certificate: Certificate) -> CertificateCheck\n\n"
          "Re-checks an exported certificate in the library's rigorous arithmetic (C++ verifyCertificate):\n"
          "mu recomputed at the point, tau proven for L again, the bound of (C2) recomputed. Returns a\n"
          "CertificateCheck, truthy when valid (`if fisheyetri.verifyCertificate(c): ...`), with the\n"
          "recomputed lowerBound and, when not valid, the reason (a malformed certificate is not valid,\n"
          "never an exception).");

    auto result = py::reinterpret_borrow<py::class_<ft::TriangulationResult>>(m.attr("TriangulationResult"));
    result.def_property_readonly(
        "certificate", [](const ft::TriangulationResult& r) { return certificateOrNone(r.certificate); },
        "certificate -> Certificate | None: with exportCertificates, the proof of a point certified by certificate 1 "
        "(kind 1, or 4 with the baseline-weighted multipliers), by the convexity region (kind 2) or by the "
        "inverse-depth certificate (kind 5), a copy; None otherwise (not certified, or the SDP step).");

    // The batches: one entry per point, aligned with points / pointIndices (None where none).
    const py::object property = py::module_::import("builtins").attr("property");
    m.attr("TriangulationBatch").attr("certificates") = property(
        py::cpp_function([](py::object self) {
            py::list out;
            for (py::handle r : self.attr("results")) out.append(r.attr("certificate"));
            return out;
        }),
        py::none(), py::none(),
        "certificates -> list[Certificate | None]: per track, with exportCertificates, its exported certificate "
        "(TriangulationResult.certificate); None where none.");
    auto observations = py::reinterpret_borrow<py::class_<ft::ObservationBatch>>(m.attr("ObservationBatch"));
    observations.def_property_readonly(
        "certificates",
        [](const ft::ObservationBatch& b) {
            py::list out;
            for (size_t p = 0; p < b.numPoints(); ++p)
                out.append(p < b.certificates.size() ? certificateOrNone(b.certificates[p]) : py::none());
            return out;
        },
        "certificates -> list[Certificate | None]: per point (aligned with pointIndices), with exportCertificates, "
        "its exported certificate; None where none.");
}

}  // namespace fisheyetri_py
