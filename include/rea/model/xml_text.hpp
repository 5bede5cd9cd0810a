// Text of the XML the model writers produce (URDF, OpenSim .osim): numbers that read back to
// the same double, escaped attribute text, comments XML accepts.
#pragma once

#include <string>

#include "rea/model/model.hpp"

namespace rea::model::xml {

/// %.17g, so the number reads back exactly; never "-0".
std::string number(double x);
/// "x y z" of number().
std::string vector(const Vec3<double>& v);
/// `s` with & < > " escaped, for attribute values and text.
std::string escaped(const std::string& s);
/// `s` fit for an XML comment, which may not contain "--" nor end in "-".
std::string comment(const std::string& s);

}  // namespace rea::model::xml
