// Marker-table checks and repairs done before any fitting: what is missing, what is unknown.
#pragma once

#include "rea/io/error.hpp"
#include "rea/io/marker_table.hpp"
#include "rea/io/plausibility.hpp"

#include <string>
#include <vector>

namespace rea::prep {

using io::Warnings;

/// Lower-case file extension without the dot ("Walk.C3D" -> "c3d"), "" if none.
std::string lowerExtension(const std::string& path);

/// Marker trajectories from a .trc or .c3d file. C3D labels lose their subject prefix
/// ("Lab2:LASI" -> "LASI", so marker-set names match) unless two labels would then clash
/// (warning). Any other extension throws io::InputError.
io::MarkerTable readMarkerFile(const std::string& path, Warnings* warnings = nullptr);
/// Same, masking coordinates beyond `ranges` as missing with a warning (the overload above
/// uses the default ranges).
io::MarkerTable readMarkerFile(const std::string& path, Warnings* warnings, const io::PlausibleRanges& ranges);

/// Removes markers that are missing (NaN) in every frame, with one warning naming them
/// (`where` says which data, e.g. the file). Returns the names removed.
std::vector<std::string> dropMissingMarkers(io::MarkerTable& markers, const std::string& where,
                                            Warnings* warnings = nullptr);

/// One warning per marker with missing frames: how many, and the first few gap intervals.
void reportGaps(const io::MarkerTable& markers, const std::string& where, Warnings* warnings = nullptr);

/// Compares trial markers with the names a marker set knows. Unknown trial markers and known
/// markers absent from the trial each give one warning listing them; no marker in common
/// throws io::InputError.
void checkMarkerNames(const io::MarkerTable& markers, const std::vector<std::string>& known,
                      Warnings* warnings = nullptr);

/// Keeps the frames with start - slack <= t <= end + slack (slack 1e-4 s).
io::MarkerTable cropMarkers(const io::MarkerTable& markers, double start, double end);

}  // namespace rea::prep
