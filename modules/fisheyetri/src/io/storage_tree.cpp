// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// cv::FileStorage's text formats into a StorageNode tree (see storage_tree.hpp): YAML with
// yaml-cpp, JSON with nlohmann-json's SAX parser, XML with tinyxml2.
#include "storage_tree.hpp"

#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <limits>
#include <set>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <tinyxml2.h>
#include <yaml-cpp/yaml.h>

namespace cv {
namespace fisheyetri {
namespace detail {

const StorageNode* StorageNode::find(const std::string& key) const {
    if (kind != MAP) return nullptr;
    for (const auto& kv : items)
        if (kv.first == key) return &kv.second;
    return nullptr;
}

namespace {

constexpr int kMaxDepth = 64;
constexpr size_t kMaxNodes = size_t(1) << 20;

// Counts nodes and checks nesting while a tree is built (a YAML alias is expanded here, so an
// alias bomb meets the node limit after 2^20 nodes instead of 9^9).
struct Budget {
    size_t nodes = 0;
    void enter(int depth) {
        if (depth > kMaxDepth) throw StorageParseError("nests more than 64 levels");
        if (++nodes > kMaxNodes) throw StorageParseError("has more than 1048576 values (YAML aliases count each time they are used)");
    }
};

// Appends child; `keys` (the keys of a MAP so far; nullptr for a SEQ) catches a repeated key.
void addItem(StorageNode& parent, std::set<std::string>* keys, std::string key, StorageNode child) {
    if (keys && !keys->insert(key).second) throw StorageParseError("duplicate key '" + key + "'");
    parent.items.emplace_back(std::move(key), std::move(child));
}

// A token as FileStorage types it: decimal integers that fit an int are INT, what strtod reads
// whole (or YAML's .nan / .inf) is REAL, the rest (and anything quoted) is STRING.
StorageNode scalar(const std::string& s, bool quoted) {
    StorageNode n;
    if (quoted) {
        n.kind = StorageNode::STRING;
        n.text = s;
        return n;
    }
    if (s.empty()) return n;
    size_t i = (s[0] == '+' || s[0] == '-') ? 1 : 0;
    bool digits = i < s.size();
    for (size_t k = i; k < s.size(); ++k) digits = digits && std::isdigit(static_cast<unsigned char>(s[k]));
    if (digits) {
        errno = 0;
        const long long v = std::strtoll(s.c_str(), nullptr, 10);
        if (errno == 0 && v >= INT_MIN && v <= INT_MAX) {
            n.kind = StorageNode::INT;
            n.number = static_cast<double>(v);
            return n;
        }
    }
    const char* begin = s.c_str();
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end != begin && *end == '\0') {
        n.kind = StorageNode::REAL;
        n.number = v;
        return n;
    }
    std::string lower;
    for (char c : s) lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    if (lower == ".nan" || lower == ".inf" || lower == "+.inf" || lower == "-.inf") {
        n.kind = StorageNode::REAL;
        n.number = lower == ".nan" ? std::numeric_limits<double>::quiet_NaN()
                                   : (lower[0] == '-' ? -1.0 : 1.0) * std::numeric_limits<double>::infinity();
        return n;
    }
    n.kind = StorageNode::STRING;
    n.text = s;
    return n;
}

// ------------------------------------------------------------------------------------ YAML

StorageNode fromYaml(const YAML::Node& y, int depth, Budget& budget) {
    budget.enter(depth);
    StorageNode n;
    switch (y.Type()) {
        case YAML::NodeType::Scalar:
            return scalar(y.Scalar(), y.Tag() == "!");  // "!": a quoted scalar
        case YAML::NodeType::Sequence:
            n.kind = StorageNode::SEQ;
            for (const YAML::Node& e : y) addItem(n, nullptr, "", fromYaml(e, depth + 1, budget));
            return n;
        case YAML::NodeType::Map: {
            n.kind = StorageNode::MAP;
            std::set<std::string> keys;
            for (const auto& kv : y) {
                if (!kv.first.IsScalar()) throw StorageParseError("a map key is not a plain name");
                addItem(n, &keys, kv.first.Scalar(), fromYaml(kv.second, depth + 1, budget));
            }
            return n;
        }
        default:
            // A tag without content (a file cut after "!!opencv-matrix") is an empty map, as
            // FileStorage reads it, so that the key is malformed rather than missing.
            if (!y.Tag().empty() && y.Tag() != "?" && y.Tag() != "!") n.kind = StorageNode::MAP;
            return n;  // null or undefined
    }
}

StorageNode parseYaml(std::string text) {
    // OpenCV's header "%YAML:1.0" is not a YAML directive: blank its line (line numbers stay).
    if (text.compare(0, 6, "%YAML:") == 0) text.erase(0, text.find('\n') == std::string::npos ? text.size() : text.find('\n'));
    YAML::Node root;
    try {
        root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
        throw StorageParseError(std::string("YAML error: ") + e.what());
    }
    Budget budget;
    return fromYaml(root, 0, budget);
}

// ------------------------------------------------------------------------------------ JSON

// nlohmann's SAX interface: builds the tree directly (its DOM would drop duplicate keys).
class JsonBuilder : public nlohmann::json_sax<nlohmann::json> {
public:
    StorageNode root;

    bool null() override { return add(StorageNode()); }
    bool boolean(bool v) override { return add(scalar(v ? "true" : "false", true)); }
    bool number_integer(number_integer_t v) override { return add(number(static_cast<double>(v), v >= INT_MIN && v <= INT_MAX)); }
    bool number_unsigned(number_unsigned_t v) override { return add(number(static_cast<double>(v), v <= INT_MAX)); }
    bool number_float(number_float_t v, const string_t&) override { return add(number(v, false)); }
    bool string(string_t& v) override { return add(scalar(v, true)); }
    bool binary(binary_t&) override { throw StorageParseError("JSON error: binary values are not supported"); }
    bool start_object(std::size_t) override { return open(StorageNode::MAP); }
    bool key(string_t& k) override {
        key_ = k;
        return true;
    }
    bool end_object() override { return close(); }
    bool start_array(std::size_t) override { return open(StorageNode::SEQ); }
    bool end_array() override { return close(); }
    bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
        throw StorageParseError(std::string("JSON error: ") + e.what());
    }

private:
    std::vector<StorageNode*> open_;  // the containers being filled, innermost last
    std::vector<std::set<std::string>> keys_;  // the keys seen in each of them
    std::string key_;
    Budget budget_;
    bool started_ = false;

    static StorageNode number(double v, bool isInt) {
        StorageNode n;
        n.kind = isInt ? StorageNode::INT : StorageNode::REAL;
        n.number = v;
        return n;
    }
    // Adds n to the innermost open container (or makes it the root); returns where it went.
    StorageNode* place(StorageNode n) {
        budget_.enter(static_cast<int>(open_.size()));
        if (open_.empty()) {
            if (started_) throw StorageParseError("JSON error: more than one top-level value");
            started_ = true;
            root = std::move(n);
            return &root;
        }
        StorageNode& parent = *open_.back();
        const bool map = parent.kind == StorageNode::MAP;
        addItem(parent, map ? &keys_.back() : nullptr, map ? key_ : std::string(), std::move(n));
        return &parent.items.back().second;  // stable: the parent grows only after this child closes
    }
    bool add(StorageNode n) {
        place(std::move(n));
        return true;
    }
    bool open(StorageNode::Kind kind) {
        StorageNode n;
        n.kind = kind;
        open_.push_back(place(std::move(n)));
        keys_.emplace_back();
        return true;
    }
    bool close() {
        open_.pop_back();
        keys_.pop_back();
        return true;
    }
};

StorageNode parseJson(const std::string& text) {
    JsonBuilder builder;
    nlohmann::json::sax_parse(text, &builder);
    return std::move(builder.root);
}

// ------------------------------------------------------------------------------------- XML

// The whitespace-separated tokens of an element's text; a token in double quotes is a string.
std::vector<StorageNode> xmlTokens(const std::string& text) {
    std::vector<StorageNode> out;
    size_t i = 0;
    while (true) {
        while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
        if (i >= text.size()) return out;
        if (text[i] == '"') {
            const size_t close = text.find('"', i + 1);
            if (close == std::string::npos) throw StorageParseError("XML error: an unterminated quoted string");
            out.push_back(scalar(text.substr(i + 1, close - i - 1), true));
            i = close + 1;
        } else {
            size_t j = i;
            while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j]))) ++j;
            out.push_back(scalar(text.substr(i, j - i), false));
            i = j;
        }
    }
}

StorageNode fromXml(const tinyxml2::XMLElement& element, int depth, Budget& budget) {
    budget.enter(depth);
    std::string text;
    std::vector<const tinyxml2::XMLElement*> children;
    for (const tinyxml2::XMLNode* c = element.FirstChild(); c; c = c->NextSibling()) {
        if (const tinyxml2::XMLElement* e = c->ToElement()) children.push_back(e);
        else if (const tinyxml2::XMLText* t = c->ToText()) text += t->Value();
        // comments, declarations and unknown nodes (<!DOCTYPE ...>) carry no data
    }
    StorageNode n;
    if (!children.empty()) {
        for (char c : text)
            if (!std::isspace(static_cast<unsigned char>(c)))
                throw StorageParseError(format("XML error: <%s> mixes text and elements", element.Name()));
        size_t anonymous = 0;
        for (const tinyxml2::XMLElement* e : children) anonymous += std::string(e->Name()) == "_";
        if (anonymous != 0 && anonymous != children.size())
            throw StorageParseError(format("XML error: <%s> mixes <_> items and named keys", element.Name()));
        n.kind = anonymous ? StorageNode::SEQ : StorageNode::MAP;
        std::set<std::string> keys;
        for (const tinyxml2::XMLElement* e : children)
            addItem(n, anonymous ? nullptr : &keys, anonymous ? std::string() : std::string(e->Name()),
                    fromXml(*e, depth + 1, budget));
        return n;
    }
    std::vector<StorageNode> tokens = xmlTokens(text);
    if (tokens.size() == 1) return std::move(tokens[0]);
    if (tokens.empty()) return n;
    n.kind = StorageNode::SEQ;
    for (StorageNode& t : tokens) {
        budget.enter(depth + 1);
        n.items.emplace_back(std::string(), std::move(t));
    }
    return n;
}

StorageNode parseXml(const std::string& text) {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
        throw StorageParseError(std::string("XML error: ") + (doc.ErrorStr() ? doc.ErrorStr() : "cannot parse"));
    const tinyxml2::XMLElement* root = doc.RootElement();
    if (!root || std::string(root->Name()) != "opencv_storage")
        throw StorageParseError("XML error: the root element is not <opencv_storage>");
    Budget budget;
    return fromXml(*root, 0, budget);
}

}  // namespace

StorageNode parseStorageText(const std::string& bytes) {
    const size_t start = bytes.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;  // UTF-8 BOM
    const std::string text = bytes.substr(start);
    if (text.compare(0, 5, "%YAML") == 0) return parseYaml(text);
    if (text.compare(0, 1, "{") == 0) return parseJson(text);
    if (text.compare(0, 5, "<?xml") == 0) return parseXml(text);
    if (text.empty()) throw StorageParseError("the file is empty");
    throw StorageParseError("not a FileStorage file: it starts with neither %YAML, { nor <?xml");
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
