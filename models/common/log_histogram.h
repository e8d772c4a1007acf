// A latency distribution in bounded memory: a log-linear histogram of non-negative integers (times
// in SystemC resolution units). Values below 2^kSubBits have a bucket each (exact); above, every
// octave [2^e, 2^(e+1)) is split into 2^kSubBits equal buckets, so a bucket's width is at most
// 1/2^kSubBits (1/64 = 1.6 %) of any value in it. A percentile is the lower bound of the bucket that
// holds the sample of its rank (nearest rank: the ceil(q * n)-th smallest), clamped to [min, max]:
// it is never above the true sample and less than 1/64 of it below. min, max and the mean are exact.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace rvp {

class LogHistogram {
public:
    static constexpr int kSubBits = 6;
    static constexpr double kResolution = 1.0 / (1u << kSubBits);  // a percentile's largest relative error

    void add(std::uint64_t value) {
        const std::size_t b = bucket(value);
        if (b >= counts_.size()) counts_.resize(b + 1, 0);
        ++counts_[b];
        if (count_ == 0 || value < min_) min_ = value;
        max_ = std::max(max_, value);
        ++count_;
        sum_ += value;
    }

    std::uint64_t count() const { return count_; }
    std::uint64_t min() const { return count_ ? min_ : 0; }
    std::uint64_t max() const { return max_; }
    // Exact as long as the sum fits 64 bits (2^64 ps is 213 days of summed latency).
    std::uint64_t sum() const { return sum_; }
    double mean() const { return count_ ? static_cast<double>(sum_) / static_cast<double>(count_) : 0.0; }

    // q in (0, 1]: see the file comment. 0 when empty.
    std::uint64_t percentile(double q) const {
        if (count_ == 0) return 0;
        const double wanted = std::ceil(q * static_cast<double>(count_));
        const std::uint64_t rank = std::clamp<std::uint64_t>(static_cast<std::uint64_t>(wanted), 1, count_);
        std::uint64_t seen = 0;
        for (std::size_t b = 0; b < counts_.size(); ++b) {
            seen += counts_[b];
            if (seen >= rank) return std::clamp(lower_bound(b), min_, max_);
        }
        return max_;
    }

    static std::size_t bucket(std::uint64_t value) {
        constexpr std::uint64_t exact = 1u << kSubBits;
        if (value < exact) return static_cast<std::size_t>(value);
        const int shift = 63 - __builtin_clzll(value) - kSubBits;  // bits below the kSubBits after the top one
        return static_cast<std::size_t>((static_cast<std::uint64_t>(shift) + 1) * exact + (value >> shift) - exact);
    }
    static std::uint64_t lower_bound(std::size_t bucket) {
        constexpr std::uint64_t exact = 1u << kSubBits;
        if (bucket < exact) return bucket;
        const std::uint64_t shift = bucket / exact - 1;
        return (exact + bucket % exact) << shift;
    }

private:
    std::vector<std::uint64_t> counts_;  // grows to the largest bucket used (64 per octave)
    std::uint64_t count_ = 0, min_ = 0, max_ = 0, sum_ = 0;
};

}  // namespace rvp
