#pragma once
// Adaptive refinement of a sweep (the sweep file's `refine`): where two neighbouring points
// end in different regimes, the point between them is added, until every such pair is
// within the target resolution. Neighbours are taken along the angle at one holdup (the
// added angle is the midpoint, on the grid of angle_step from the sweep's lowest angle) and
// along the holdup at one angle (the added holdup is the one of refine.mass_holdups nearest
// the middle, strictly between). A point added at a new holdup row brings that row's
// neighbours in angle with it where they already exist in the rows either side, so that the
// row can be bisected in turn. Pure: the labels come from the caller.
#include <string>
#include <utility>
#include <vector>

namespace chuteflow::sweep {

struct LabelledPoint {
    double angle_deg = 0, mass_holdup = 0;
    std::string label; // the regime; empty: not known yet (the point has not finished)
};

struct RefinementTarget {
    double angle_step = 2;            // the resolution in angle (deg)
    double angle_origin = 0;          // the angle grid's origin (the sweep's lowest angle)
    std::vector<double> mass_holdups; // the holdups it may add (empty: none)
};

// The points to add, (angle_deg, mass_holdup), none already among `points`. Empty when the
// boundaries are found to the resolution, or when the pairs that differ wait for a label.
std::vector<std::pair<double, double>> refinement(const std::vector<LabelledPoint>& points,
                                                  const RefinementTarget& target);

} // namespace chuteflow::sweep
