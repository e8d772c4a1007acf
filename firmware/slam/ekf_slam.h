/* The EKF-SLAM front-end of the robot's firmware: everything of the reference filter
 * (rtl/ekf/ref, Ekf<float> with landmark_init = inverse_jacobian) that is not the EKF engine's
 * O(n^2) loops: motion model, G, V, M_t and Sigma_RR; expected measurement, its 3x6 Jacobian, Psi
 * and its cofactor inverse, Mahalanobis association, the map-cell rule; the inverse measurement
 * model, Jr, Jz and Sigma_LL; angle wrapping. The engine's part (rtl/ekf/README.md, the contract of
 * issue 5) is called through `struct ekf_slam_engine`, so the same C runs on the robot (the MMIO
 * driver firmware/drivers/ekf_engine.c) and on the host (the engine's C++ model), where it equals
 * Ekf<float> bit for bit (tests/slam_fw).
 *
 * The state lives in the engine's store: mean in words [0, D), then Sigma's upper triangle packed
 * by rows (D = 3 + 3 max_landmarks), float32 bit patterns. C99, float only (RV32F), except one
 * double expression at init that the reference evaluates in double. Compile with
 * -ffp-contract=off: a fused multiply-add rounds differently from the reference. */
#ifndef EKF_SLAM_H
#define EKF_SLAM_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define EKF_SLAM_MAX_LANDMARKS 100u /* slots the front-end keeps counters for (= SLAM_MAX_LANDMARKS) */

enum ekf_slam_parametrisation { EKF_SLAM_CYLINDRICAL = 0, EKF_SLAM_CARTESIAN = 1 };

/* The keys of model "ekf" the front-end uses, as float (what the reference casts them to). */
struct ekf_slam_config {
    uint32_t max_landmarks;   /* 1 .. EKF_SLAM_MAX_LANDMARKS */
    uint32_t parametrisation; /* enum ekf_slam_parametrisation */
    float gate, new_landmark_threshold;
    float k1, k2, k3, k4;
    float sigma_range_mm, sigma_bearing_rad, sigma_height_mm;
    float cell_range_mm, cell_height_mm, cell_angle_deg;
};

/* One engine operation, the registers of models/ekf/ekf_regs.def. */
enum ekf_slam_engine_op { EKF_SLAM_OP_PREDICT = 0, EKF_SLAM_OP_ADD_LANDMARK = 1, EKF_SLAM_OP_UPDATE = 2 };
struct ekf_slam_engine_command {
    uint32_t op;       /* enum ekf_slam_engine_op */
    uint32_t capacity; /* D */
    uint32_t size;     /* n = 3 + 3N */
    uint32_t slot;     /* UPDATE */
    float m[3][6];     /* G or Jr in columns 0..2, h (UPDATE) */
    float psi_inv[3][3];
    float nu[3];
};

/* The engine backend: runs one operation over `store` (the one given to ekf_slam_init) and
 * returns 0, or non-zero when the engine refused or faulted (nothing is then trusted). */
struct ekf_slam_engine {
    int (*run)(void* context, const struct ekf_slam_engine_command* command);
    void* context;
};

/* The association unit (rtl/ekf/verilog/ekf_assoc.v, slam.accelerate = association): for one
 * observation the front-end fills one row per landmark with its expected measurement's Jacobian,
 * the innovation and a skip flag (degenerate prediction); the unit computes Psi from the store's
 * Sigma blocks, its inverse and Pi for every row, and returns the best and second-best landmark. */
struct ekf_slam_association_row {
    float h[3][6];
    float nu[3];
    uint32_t skip;
};
struct ekf_slam_association_result {
    int32_t best, second; /* slot, or -1 */
    float best_pi, second_pi;
    float best_psi_inv[3][3];
};
/* load_row: row `slot` of the unit's table. run: ASSOCIATE over the landmarks of state size n = `size`
 * (capacity D as the engine's); returns 0, or non-zero when the unit refused or faulted. */
struct ekf_slam_associator {
    void (*load_row)(void* context, uint32_t slot, const struct ekf_slam_association_row* row);
    int (*run)(void* context, uint32_t capacity, uint32_t size, const float q_diag[3],
               struct ekf_slam_association_result* result);
    void* context;
};

enum ekf_slam_outcome_kind {
    EKF_SLAM_MATCHED = 0,
    EKF_SLAM_NEW,
    EKF_SLAM_DROPPED_AMBIGUOUS,
    EKF_SLAM_DROPPED_BY_CELL,
    EKF_SLAM_DROPPED_FULL,
    EKF_SLAM_DROPPED_DEGENERATE
};

struct ekf_slam_observation {
    float z_r;     /* horizontal distance robot -> landmark (mm), >= 0 */
    float z_alpha; /* bearing from the heading, counter-clockwise positive (rad) */
    float z_z;     /* height (mm) */
};

struct ekf_slam_outcome {
    uint32_t kind;     /* enum ekf_slam_outcome_kind */
    int32_t landmark;  /* slot for MATCHED / NEW, blocking slot for DROPPED_BY_CELL, else -1 */
    float mahalanobis; /* Pi of the chosen hypothesis (new_landmark_threshold for the new one) */
};

struct ekf_slam_stats {
    uint32_t matched, added, dropped_ambiguous, dropped_by_cell, dropped_full, dropped_degenerate;
};

enum ekf_slam_status {
    EKF_SLAM_OK = 0,
    EKF_SLAM_ERR_CONFIG = -1, /* a parameter out of range; ekf_slam_init's *bad_field names it */
    EKF_SLAM_ERR_INPUT = -2,  /* non-finite motion, or an observation not finite or with z_r < 0 */
    EKF_SLAM_ERR_ENGINE = -3  /* the engine refused an operation: the state is no longer valid */
};

struct ekf_slam {
    struct ekf_slam_config config;
    struct ekf_slam_engine engine;
    uint32_t* store;
    uint32_t capacity;       /* D */
    uint32_t landmark_count; /* N */
    float q_diag[3];         /* Q_t diagonal */
    float cell_half[3];      /* half cell widths in (k_r, k_alpha, k_z) */
    struct ekf_slam_stats stats;
    uint32_t updates[EKF_SLAM_MAX_LANDMARKS]; /* Kalman updates per slot, creation excluded */
    uint32_t engine_operations;
    struct ekf_slam_associator associator; /* run == NULL: association in software */
};

/* Words of the store for capacity D: D + D (D + 1) / 2. */
uint32_t ekf_slam_store_words(uint32_t capacity);
/* Word of Sigma(r, c) in the store (either triangle). */
uint32_t ekf_slam_sigma_word(uint32_t capacity, uint32_t r, uint32_t c);

/* Checks the config like the reference's validate(), zeroes the store (mu_0 = 0, Sigma_0 robot
 * block 0; the landmark rows are written when a landmark is added) and keeps the engine. Returns
 * EKF_SLAM_OK or EKF_SLAM_ERR_CONFIG with *bad_field (may be NULL) naming the field. */
int ekf_slam_init(struct ekf_slam* ekf, const struct ekf_slam_config* config, uint32_t* store,
                  struct ekf_slam_engine engine, const char** bad_field);

/* Hands the association of every later update to `associator` (run == NULL: back to software). The
 * decisions and the state stay those of the software path: the unit's arithmetic is the same
 * operation order in float32 (rtl/ekf/README.md), and the Kalman update recomputes the chosen
 * landmark's Psi^-1 in software as before. */
void ekf_slam_set_associator(struct ekf_slam* ekf, struct ekf_slam_associator associator);

/* Motion update with the odometry increment (docs/thesis.md 5.5). */
int ekf_slam_predict(struct ekf_slam* ekf, float u_r, float u_beta);

/* Measurement update with unknown correspondences (docs/thesis.md 5.6), `outcomes` gets one entry per
 * observation. Every observation is checked before the state changes (*bad_index, may be NULL,
 * names the first bad one). */
int ekf_slam_update(struct ekf_slam* ekf, const struct ekf_slam_observation* observations, uint32_t count,
                    struct ekf_slam_outcome* outcomes, uint32_t* bad_index);

uint32_t ekf_slam_state_size(const struct ekf_slam* ekf); /* n = 3 + 3N */
float ekf_slam_mean(const struct ekf_slam* ekf, uint32_t index);
float ekf_slam_sigma(const struct ekf_slam* ekf, uint32_t r, uint32_t c);
/* Landmark `slot` in map cartesian (x, y, z) mm, whatever the parametrisation. */
void ekf_slam_landmark_xyz(const struct ekf_slam* ekf, uint32_t slot, float xyz[3]);

/* Camera point (Bouguet axes: x right, y down, z forward, mm) to the measurement, with the camera
 * mount on the robot (rtl/ekf/ref/camera_measurement.h, docs/thesis.md 5.3 note). */
struct ekf_slam_observation ekf_slam_camera_point_to_observation(float x, float y, float z, float forward_mm,
                                                                 float left_mm, float height_mm);

/* The reference's wrap to (-pi, pi] (ekf_models.h wrap_angle<float>). */
float ekf_slam_wrap_angle(float angle);

#ifdef __cplusplus
}
#endif

#endif
