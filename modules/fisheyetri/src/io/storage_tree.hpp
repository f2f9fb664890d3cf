// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The text formats cv::FileStorage writes (YAML, JSON, XML), parsed by well-kept parsers
// (yaml-cpp, nlohmann-json, tinyxml2) into one small tree, so that untrusted bytes never reach
// OpenCV's own parsers (OpenCV 4.6's crash on some of them; test/fuzz/corpus/omnidir_*).
#ifndef FISHEYETRI_SRC_IO_STORAGE_TREE_HPP
#define FISHEYETRI_SRC_IO_STORAGE_TREE_HPP

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cv {
namespace fisheyetri {
namespace detail {

/** One node: a scalar (INT, REAL, STRING), a NONE (an empty value), a SEQ or a MAP. Scalars are
 * typed as FileStorage types them: a plain (unquoted) token is INT when it is a decimal integer
 * that fits 32 bits, REAL when strtod reads all of it (".nan", ".inf" included), else STRING. */
struct StorageNode {
    enum Kind { NONE, INT, REAL, STRING, SEQ, MAP };
    Kind kind = NONE;
    double number = 0.0;  // INT, REAL
    std::string text;     // STRING
    std::vector<std::pair<std::string, StorageNode>> items;  // SEQ (empty keys) and MAP, in file order

    bool isNumber() const { return kind == INT || kind == REAL; }
    /** The first item of a MAP with this key, or nullptr. */
    const StorageNode* find(const std::string& key) const;
};

/** Thrown by parseStorageText with the reason (a parser's message, a limit). */
struct StorageParseError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/** Parses bytes the way cv::FileStorage picks their format, by their start (after a UTF-8 BOM):
 * "%YAML" (OpenCV's "%YAML:1.0" header line is accepted), "{" (JSON) or "<?xml" (the
 * `opencv_storage` root element; `<_>` children make a sequence, a text of several tokens is a
 * sequence, `type_id` attributes are ignored as FileStorage's matrix reader ignores them).
 * Limits: 64 levels of nesting and 2^20 nodes (a YAML alias bomb is refused, not expanded);
 * a key repeated in one map is an error. Throws StorageParseError. */
StorageNode parseStorageText(const std::string& bytes);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
