#include "sweep/refinement.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace chuteflow::sweep {

namespace {
constexpr double kSlack = 1e-9;

const LabelledPoint* at(const std::vector<LabelledPoint>& points, double angle, double holdup) {
    for (const LabelledPoint& p : points)
        if (std::abs(p.angle_deg - angle) < kSlack && std::abs(p.mass_holdup - holdup) < kSlack)
            return &p;
    return nullptr;
}

// The angle on the target's grid nearest the middle of (a, b), strictly inside; NaN if the
// pair is already within the resolution.
double middle_angle(double a, double b, const RefinementTarget& t) {
    if (b - a <= t.angle_step + kSlack) return NAN;
    double m =
        t.angle_origin + t.angle_step * std::round((0.5 * (a + b) - t.angle_origin) / t.angle_step);
    if (m <= a + kSlack) m += t.angle_step;
    if (m >= b - kSlack) m -= t.angle_step;
    return m > a + kSlack && m < b - kSlack ? m : NAN;
}

// The holdup of the target's list nearest the middle of (a, b), strictly inside; NaN if none.
double middle_holdup(double a, double b, const RefinementTarget& t) {
    double best = NAN;
    for (double h : t.mass_holdups)
        if (h > a + kSlack && h < b - kSlack &&
            (std::isnan(best) || std::abs(h - 0.5 * (a + b)) < std::abs(best - 0.5 * (a + b))))
            best = h;
    return best;
}
} // namespace

std::vector<std::pair<double, double>> refinement(const std::vector<LabelledPoint>& points,
                                                  const RefinementTarget& target) {
    std::vector<std::pair<double, double>> out;
    const auto add = [&](double angle, double holdup) {
        if (at(points, angle, holdup)) return;
        for (const auto& [a, h] : out)
            if (std::abs(a - angle) < kSlack && std::abs(h - holdup) < kSlack) return;
        out.emplace_back(angle, holdup);
    };
    // Rows (one holdup) and columns (one angle), each sorted.
    std::map<double, std::vector<const LabelledPoint*>> rows, columns;
    for (const LabelledPoint& p : points) {
        rows[p.mass_holdup].push_back(&p);
        columns[p.angle_deg].push_back(&p);
    }
    for (auto& [holdup, row] : rows) {
        std::sort(row.begin(), row.end(),
                  [](auto* a, auto* b) { return a->angle_deg < b->angle_deg; });
        for (std::size_t k = 1; k < row.size(); ++k) {
            const LabelledPoint &a = *row[k - 1], &b = *row[k];
            if (a.label.empty() || b.label.empty() || a.label == b.label) continue;
            const double m = middle_angle(a.angle_deg, b.angle_deg, target);
            if (!std::isnan(m)) add(m, holdup);
        }
    }
    for (auto& [angle, column] : columns) {
        std::sort(column.begin(), column.end(),
                  [](auto* a, auto* b) { return a->mass_holdup < b->mass_holdup; });
        for (std::size_t k = 1; k < column.size(); ++k) {
            const LabelledPoint &a = *column[k - 1], &b = *column[k];
            if (a.label.empty() || b.label.empty() || a.label == b.label) continue;
            const double h = middle_holdup(a.mass_holdup, b.mass_holdup, target);
            if (std::isnan(h)) continue;
            add(angle, h);
            // The new row's neighbours in angle: the nearest angles on either side at which
            // both rows around it have points, so that the new row can be bisected too.
            const auto& lower = rows[a.mass_holdup];
            for (int side : {-1, 1}) {
                double best = NAN;
                for (const LabelledPoint* q : lower) {
                    const double d = (q->angle_deg - angle) * side;
                    if (d > kSlack && at(points, q->angle_deg, b.mass_holdup) &&
                        (std::isnan(best) || d < (best - angle) * side))
                        best = q->angle_deg;
                }
                if (!std::isnan(best)) add(best, h);
            }
        }
    }
    return out;
}

} // namespace chuteflow::sweep
