// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The table of the TriangulationParams fields: name, type, range, default and documentation of
// each, the one place that TriangulationParams::check() and its messages, the Python docstrings,
// the stubs, the CLI's options and doc/settings.md read.
#ifndef OPENCV_FISHEYETRI_PARAMS_TABLE_HPP
#define OPENCV_FISHEYETRI_PARAMS_TABLE_HPP

#include <string>
#include <variant>
#include <vector>

#include "opencv2/fisheyetri/result.hpp"

namespace cv {
namespace fisheyetri {

//! @addtogroup fisheyetri
//! @{

/** @brief One end of a setting's range: its value, as the messages write it ("1e-2", "pi/2"),
 * and whether it is excluded (an open end). */
struct CV_EXPORTS ParamBound {
    double value = 0.0;
    std::string text;   //!< how check()'s messages and the docs write the value
    bool open = false;  //!< true: the value itself is out of range
};

/** @brief One allowed value of an enum setting (TriangulationMethod, InlierRule). */
struct CV_EXPORTS ParamChoice {
    std::string name;  //!< the constant's name, "METHOD_AUTO"
    int value = 0;
    std::string doc;   //!< what it does, a phrase
};

/** @brief A row of the settings table: one field of TriangulationParams.
 *
 * An int or double field has a range [low, high] (either end may be open; a double must also be
 * finite); an enum field (an int with choices) takes one of its choices; a bool takes any value.
 * The default is the struct's own initializer (TriangulationParams()), read through `member`. */
struct CV_EXPORTS ParamField {
    std::string name;  //!< the C++ (and Python) name
    std::variant<int TriangulationParams::*, double TriangulationParams::*, bool TriangulationParams::*> member;
    ParamBound low, high;              //!< int and double fields (unused for enum and bool fields)
    std::vector<ParamChoice> choices;  //!< enum fields: the allowed values, in the order messages list them
    std::string unit;                  //!< "radians", or empty
    std::string rangeNote;             //!< appended to the range in messages, e.g. "0 = outlier handling off"
    std::string doc;                   //!< what the field means: one sentence, no range, no default (an enum's
                                       //!< choices have their own)
    std::string defaultDoc;            //!< why the default is what it is (may be empty)
    std::string rangeDoc;              //!< why the range is what it is (may be empty)

    /** "int", "float" or "bool" (an enum field is an int). */
    std::string typeName() const;
    bool isEnum() const { return !choices.empty(); }
    /** The allowed values in words, as check()'s message ends: "in [1e-12, 1e-2]",
     * "in [0, pi/2) radians (0 = outlier handling off)"; for an enum "A, B or C"; "" for a bool. */
    std::string rangeText() const;
    /** The field's value in `p`, as the docs write it: "1e-6", "500", "false", "METHOD_AUTO". */
    std::string valueText(const TriangulationParams& p) const;
    /** The field's value in `p` as a double (bool: 0 or 1). */
    double value(const TriangulationParams& p) const;
    /** Whether the field's value in `p` is allowed. */
    bool accepts(const TriangulationParams& p) const;
    /** The cv::Exception message for a value that is not allowed, prefixed by `where`:
     * "where: minDistanceRel = 0 is out of range; it must be in [1e-12, 1e-2]",
     * "where: method 42 is not available (use METHOD_ALGEBRAIC, ...)". */
    std::string refusal(const TriangulationParams& p, const char* where) const;
};

/** @brief Every field of TriangulationParams, in the order of the struct. TriangulationParams::check()
 * tests them in this order. */
CV_EXPORTS const std::vector<ParamField>& triangulationParamFields();

/** @brief How the settings table writes a number: a power of ten below 0.1 or from 1e6 on as
 * "1e-2", "1e12"; otherwise the shortest form that reads back ("500", "0.5"). */
CV_EXPORTS std::string formatSettingNumber(double v);

//! @}

}  // namespace fisheyetri
}  // namespace cv

#endif
