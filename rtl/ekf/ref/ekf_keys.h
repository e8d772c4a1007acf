// Scenario keys of the EKF (model name "ekf") and their conversion to EkfParams.
#pragma once

#include "ekf/ref/camera_measurement.h"
#include "ekf/ref/ekf_params.h"
#include "vp/config/config.h"

namespace rvp::ekf {

// Declarations only (ekf_keys.cpp): defaults equal EkfParams{} and CameraMount{}.
rvp::config::ModelSpec ekf_config_spec();

// Effective values of the "ekf" section (ekf_params_from_config.cpp).
EkfParams ekf_params_from(const rvp::config::Section& section);
CameraMount camera_mount_from(const rvp::config::Section& section);

}  // namespace rvp::ekf
