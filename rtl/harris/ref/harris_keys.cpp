#include "harris/ref/harris_keys.h"

#include <string>

namespace rvp::harris {

rvp::config::ModelSpec harris_config_spec() {
    using rvp::config::Kind;
    rvp::config::ModelSpec spec;
    spec.name = "harris";
    spec.doc = "colour Harris corner core (thesis stage 1 + stage 2, threshold, NMS)";
    // Fields assigned by name so the spec stays right if KeySpec grows.
    rvp::config::KeySpec threshold;
    threshold.name = "threshold";
    threshold.kind = Kind::Integer;
    threshold.default_text = std::to_string(kDefaultThreshold);
    threshold.min_text = "0";
    threshold.max_text = std::to_string(kMaxThreshold);
    threshold.doc = "corner candidate when R > threshold; R on the hardware scale "
                    "(gradients >>5, sums >>6, k = 1/16 as >>4)";
    spec.keys.push_back(threshold);

    rvp::config::KeySpec nms_window;
    nms_window.name = "nms_window";
    nms_window.kind = Kind::Integer;
    nms_window.default_text = std::to_string(kDefaultNmsWindow);
    nms_window.min_text = std::to_string(kMinNmsWindow);
    nms_window.max_text = std::to_string(kMaxNmsWindow);
    nms_window.doc = "non-maximum suppression in pixels: at most one corner in any "
                     "nms_window x nms_window area";
    spec.keys.push_back(nms_window);
    return spec;
}

HarrisParams harris_params_from(const rvp::config::Section& section) {
    HarrisParams params;
    params.threshold = section.integer("threshold");
    params.nms_window = static_cast<int>(section.integer("nms_window"));
    validate(params);
    return params;
}

}  // namespace rvp::harris
