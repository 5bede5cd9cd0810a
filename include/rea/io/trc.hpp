// OpenSim / Motion Analysis .trc marker files.
//
// Layout read and written:
//   PathFileType  4  (X/Y/Z)  <file name>
//   DataRate CameraRate NumFrames NumMarkers Units OrigDataRate OrigDataStartFrame OrigNumFrames
//   <values>
//   Frame#  Time  <name1>  <tab> <tab> <name2> ...
//           <tab> X1 Y1 Z1 X2 Y2 Z2 ...
//   (optional blank line)
//   <frame> <time> <x y z per marker> ...
//
// Reading rules (see MarkerTable for the result):
//  * Units "mm", "cm" or "m" (case-insensitive) are converted to metres; anything else throws.
//  * A blank cell, or an explicit "NaN", makes that marker missing (NaN) in that frame; so does
//    a marker that is exactly (0, 0, 0) (the usual way to write "not seen").
//  * Frame times: many writers round the Time column (subject01_walk1.trc holds 3 decimals at
//    60 Hz). When every time agrees with t0 + (frame - frame0) / DataRate to within 0.5 ms, the
//    times are taken from the frame numbers and the rate; otherwise the Time column is used as
//    is and a warning says so.
//  * NumFrames or NumMarkers disagreeing with the data is repaired (the data wins) with a
//    warning. Rows with the wrong number of cells, non-numeric cells, unknown units, missing
//    header fields and files without data throw InputError naming file, line and field.
#pragma once

#include "rea/io/error.hpp"
#include "rea/io/marker_table.hpp"

#include <string>

namespace rea::io {

/// Reads a .trc file. Warnings about repairs are appended to *warnings if given.
MarkerTable readTrc(const std::string& path, Warnings* warnings = nullptr);

/// Writes a .trc file in millimetres with `decimals` digits after the point. Missing (NaN)
/// samples are written as blank cells. Reading the file back gives every coordinate to within
/// 0.5 * 10^-decimals mm (a marker at exactly (0,0,0) reads back as missing, by the rule above).
/// Throws InputError if the table is inconsistent or the file cannot be written.
void writeTrc(const std::string& path, const MarkerTable& table, int decimals = 6);

}  // namespace rea::io
