#pragma once
// The closed grain-grain contacts of a chunk of rows, laid out for the law in lanes.
//
// The grain-grain loop works in three passes over a chunk of rows: it finds the touching
// pairs and copies their two grains' states here (scalar: which pairs touch is a branch per
// pair), `evaluate` runs the law over them a pack of contacts at a time (core/lanes.hpp), and
// the loop then adds the loads in the rows' order. A lane takes the operations of a scalar
// evaluation, so the loads, their order of summation and the trajectory are bitwise those
// of one contact at a time, whatever the pack's width.
#include "core/contact_kinematics.hpp"
#include "core/lanes.hpp"
#include "core/staggered_allocator.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace chuteflow::core {

class ContactBatch {
public:
    // The fields of a contact: inputs, the law's outputs, then its history (input and output:
    // updated in place) and, for a law with the rolling couple, that couple. Stored pack by
    // pack (a pack's kWidth contacts, field after field), so that a contact's fields lie at
    // fixed offsets from one pointer (`at`) and a field of a pack is one aligned load.
    // clang-format off
    enum Field : int {
        dx, dy, dz, r2,               // separation x_i - x_j (minimum image) and its square
        ri, rj, mi, mj,               // radii and masses
        vix, viy, viz, wix, wiy, wiz, // grain i's velocity and spin
        vjx, vjy, vjz, wjx, wjy, wjz, // grain j's
        fx, fy, fz,                   // force on i
        tx, ty, tz,                   // torque per radius (see ContactLoad)
        kHistoryField                 // the law's history: fields kHistoryField + h
    };
    // clang-format on
    // A law's fields: the above, its history, its rolling couple (mx, my, mz on i).
    template <class Law>
    struct Layout {
        static constexpr int kRollingField = kHistoryField + Law::kHistory;
        static constexpr int kFields = kRollingField + (Law::kRolling ? 3 : 0);
    };

    // Empties the batch and makes room for n contacts of law Law in `rows` rows.
    template <class Law>
    void reset(std::size_t n, std::size_t rows) {
        size_ = 0;
        row_end_.clear();
        row_end_.reserve(rows);
        const std::size_t padded = round_up(n);
        const int fields = Layout<Law>::kFields;
        if (padded > capacity_ || fields != fields_) {
            capacity_ = std::max(capacity_, round_up(padded + padded / 2));
            fields_ = fields;
            data_.assign(static_cast<std::size_t>(fields_) * capacity_, 0.0);
            pair.resize(capacity_);
            partner.resize(capacity_);
        }
    }
    std::size_t size() const { return size_; }
    // Closes the current row with the batch's first `size` contacts filled (within the room
    // `reset` made): the row's are those since the previous row's end.
    void end_row(std::size_t size) {
        size_ = size;
        row_end_.push_back(size);
    }
    std::size_t row_end(std::size_t row) const { return row_end_[row]; }
    // Contact e's fields (the batch reset for Law): field f at at<Law>(e)[f * kWidth].
    template <class Law>
    double* at(std::size_t e) {
        return data_.data() + offset<Layout<Law>::kFields>(e);
    }
    template <class Law>
    const double* at(std::size_t e) const {
        return data_.data() + offset<Layout<Law>::kFields>(e);
    }
    static constexpr std::size_t kWidth = Lanes::size();

    std::vector<std::uint32_t> pair;    // the contact's index in the neighbour list
    std::vector<std::uint32_t> partner; // grain j

    // The law over every contact (forces, torques per radius, histories, couples); returns
    // the largest overlap relative to the smaller diameter.
    template <class Law>
    double evaluate(const Law& law);

private:
    template <int kFields>
    static std::size_t offset(std::size_t e) {
        return (e / kWidth * kFields) * kWidth + e % kWidth;
    }
    static std::size_t round_up(std::size_t n) { return (n + kWidth - 1) / kWidth * kWidth; }
    // The last pack's unused lanes hold a contact just touching (zero overlap and velocity),
    // so that they compute finite loads that are never read.
    template <class Law>
    void pad();

    std::size_t size_ = 0, capacity_ = 0;
    int fields_ = 0;
    std::vector<std::size_t> row_end_;
    GrainVector<double> data_; // line-aligned; each field's array is a whole number of packs
};

template <class Law>
void ContactBatch::pad() {
    for (std::size_t e = size_; e < round_up(size_); ++e) {
        double* c = at<Law>(e);
        for (int f = 0; f < Layout<Law>::kFields; ++f) c[f * kWidth] = 0.0;
        c[dx * kWidth] = c[r2 * kWidth] = 1.0;
        c[ri * kWidth] = c[rj * kWidth] = 0.5;
        c[mi * kWidth] = c[mj * kWidth] = 1.0;
    }
}

template <class Law>
double ContactBatch::evaluate(const Law& law) {
    pad<Law>();
    Lanes largest = 0.0;
    constexpr int kRolling = Layout<Law>::kRollingField;
    for (std::size_t e = 0; e < size_; e += kWidth) {
        double* pack = at<Law>(e);
        const auto in = [&](int f) { return Lanes(pack + f * kWidth, stdx::vector_aligned); };
        const auto out = [&](int f, const Lanes& v) {
            v.copy_to(pack + f * kWidth, stdx::vector_aligned);
        };
        const Lanes r_i = in(ri), r_j = in(rj);
        const ContactKinematicsT<Lanes> c = grain_pair_kinematics<Lanes>(
            {in(dx), in(dy), in(dz)}, root(in(r2)), r_i, r_j, {in(vix), in(viy), in(viz)},
            {in(wix), in(wiy), in(wiz)}, {in(vjx), in(vjy), in(vjz)}, {in(wjx), in(wjy), in(wjz)},
            in(mi), in(mj));
        HistoryT<Lanes, Law::kHistory> history;
        for (int h = 0; h < Law::kHistory; ++h) history[h] = in(kHistoryField + h);
        const ContactLoadT<Lanes> load = law.apply(c, history);
        for (int h = 0; h < Law::kHistory; ++h) out(kHistoryField + h, history[h]);
        out(fx, load.force.x), out(fy, load.force.y), out(fz, load.force.z);
        out(tx, load.torque_per_radius.x), out(ty, load.torque_per_radius.y);
        out(tz, load.torque_per_radius.z);
        if constexpr (Law::kRolling) {
            out(kRolling, load.rolling_torque.x), out(kRolling + 1, load.rolling_torque.y);
            out(kRolling + 2, load.rolling_torque.z);
        }
        largest = stdx::max(largest, c.overlap / (2.0 * stdx::min(r_i, r_j)));
    }
    return stdx::hmax(largest);
}

} // namespace chuteflow::core
