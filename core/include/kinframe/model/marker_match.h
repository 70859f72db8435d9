#pragma once
// Matching a lab's marker labels to the model's markers by name (resources/models/
// marker_synonyms.json): what `kinframe-cli init` and the new-session wizard propose as a
// session's marker_map.

#include "kinframe/model/body_model.h"
#include "kinframe/util/result.h"

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace kinframe {

/// The synonym table: per side-less key ("ASI", "KNEL") the names labs use for it.
struct MarkerSynonyms {
    std::map<std::string, std::vector<std::string>> sided;    // "ASI" → asi, asis, ias …
    std::map<std::string, std::vector<std::string>> sideless; // "CLAV" → clav, ij, snj …
    std::map<std::string, std::vector<std::string>> clusters; // "TH" → th, thigh … (+ 1-4)
};

/// Loads a synonym table; errors name the file and the key at fault.
Result<MarkerSynonyms> loadMarkerSynonyms(const std::string& path);
/// resources/models/marker_synonyms.json of the source tree.
std::string getDefaultMarkerSynonymsPath();

/// A label without its subject prefix ("Jane:RASI" → "RASI", as Vicon Nexus writes each
/// subject's markers); the label itself when it has none.
std::string_view stripSubjectPrefix(std::string_view label);

/// The words of a name as labs write them: split at separators and where a lower-case letter
/// meets an upper-case one ("RightASIS" → right, asis; "Knee_Flex" → knee, flex), lower-cased.
std::vector<std::string> splitNameWords(const std::string& name);

/// The model marker a file label names ("Subject:R_IAS" → "RASI"), or "" when none.
std::string matchMarkerLabel(const std::string& label, const MarkerSynonyms& synonyms);

struct MarkerMapProposal {
    /// Model marker → file label, for every marker matched.
    std::map<std::string, std::string> matched;
    /// Model markers no label names, in the model's order.
    std::vector<std::string> unmatchedMarkers;
    /// File labels that name no model marker, in the file's order.
    std::vector<std::string> unusedLabels;
    /// Labels that name a marker an earlier label already took: "label (also RASI)".
    std::vector<std::string> duplicates;
    /// The session's marker_map: the matched pairs whose label, without a subject prefix
    /// ("Jane:"), is not the marker's own name; the prefix is left out (labels are found behind
    /// one when a session is processed).
    [[nodiscard]] std::map<std::string, std::string> getMarkerMap() const;
};

/// Proposes the map of the model's measured markers (anatomical and cluster) onto labels. A
/// label equal to a marker's name takes it first; then labels in file order.
MarkerMapProposal proposeMarkerMap(const BodyModel& model, const std::vector<std::string>& labels,
                                   const MarkerSynonyms& synonyms);

/// The measured markers (indices into mbLabels) a segment's frame needs: with fromCluster, a
/// calibrated cluster's four markers (a trial); otherwise the markers of its three-point
/// definition, derived points expanded, and its cluster's markers (a static trial).
std::vector<int> getSegmentMarkers(const BodyModel& model, const SegmentDef& segment,
                                   bool fromCluster);

/// "no RANKM, RANKL" when some of the markers are not present, else "".
std::string describeMissingMarkers(const BodyModel& model, const std::vector<int>& markers,
                                   const std::vector<bool>& present);

/// The segments that cannot be computed from the markers present: per segment not listed, its
/// reason ("R_leg: no RANKM"). present holds the model's measured labels that a file has.
std::map<std::string, std::string> findUnavailableSegments(const BodyModel& model,
                                                           const std::vector<bool>& present);

} // namespace kinframe
