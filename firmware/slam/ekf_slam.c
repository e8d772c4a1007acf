/* EKF-SLAM front-end (ekf_slam.h). Every function mirrors rtl/ekf/ref/ekf_models.h and ekf.cpp
 * expression by expression: the same operands, the same association of every sum (a sum that
 * starts "acc = 0" in the reference starts from +0.0f here too), sinf/cosf/atan2f/sqrtf/fmodf where
 * the reference calls std::sin(float) etc. Comments cite the reference's equations. */
#include "ekf_slam.h"

#include <math.h>
#include <string.h>

#define EKF_PI ((float)3.14159265358979323846)
#define SINGULAR_RADIUS_MM ((float)1e-3)     /* kSingularRadiusMm<float> */
#define DEGENERATE_DISTANCE_MM ((float)1e-3) /* kDegenerateDistanceMm<float> */

/* The store holds float bit patterns in 32-bit words; memcpy keeps the accesses free of aliasing
 * assumptions (it compiles to one load or store). */
static float load(const uint32_t* store, uint32_t word) {
    float value;
    memcpy(&value, &store[word], sizeof value);
    return value;
}

static void save(uint32_t* store, uint32_t word, float value) { memcpy(&store[word], &value, sizeof value); }

uint32_t ekf_slam_store_words(uint32_t capacity) { return capacity + capacity * (capacity + 1u) / 2u; }

uint32_t ekf_slam_sigma_word(uint32_t capacity, uint32_t r, uint32_t c) {
    if (r > c) {
        const uint32_t t = r;
        r = c;
        c = t;
    }
    /* Row r of the packed upper triangle starts after D + (D) + (D - 1) + ... + (D - r + 1) words. */
    return capacity + r * capacity - r * (r - 1u) / 2u + (c - r); /* r = 0: the product is 0 */
}

static float mean_at(const struct ekf_slam* ekf, uint32_t i) { return load(ekf->store, i); }
static void set_mean(struct ekf_slam* ekf, uint32_t i, float v) { save(ekf->store, i, v); }
static float sigma_at(const struct ekf_slam* ekf, uint32_t r, uint32_t c) {
    return load(ekf->store, ekf_slam_sigma_word(ekf->capacity, r, c));
}
static void set_sigma(struct ekf_slam* ekf, uint32_t r, uint32_t c, float v) {
    save(ekf->store, ekf_slam_sigma_word(ekf->capacity, r, c), v);
}

float ekf_slam_wrap_angle(float angle) {
    const float two_pi = 2.0f * EKF_PI;
    if (angle > -EKF_PI && angle <= EKF_PI) return angle;
    float shifted = fmodf(angle + EKF_PI, two_pi);
    if (shifted <= 0.0f) shifted += two_pi;
    return shifted - EKF_PI;
}

/* ---- models (ekf_models.h) ---- */

struct motion_step {
    float pose[3];
    float G[3][3];
    float V[3][2];
};

/* Translate u_r along the old heading, then rotate by u_beta [eq 4.1-4.5], with G and V. */
static void motion_model(const float old_pose[3], float u_r, float u_beta, struct motion_step* step) {
    const float rho = old_pose[0];
    const float alpha = old_pose[1];
    const float beta = old_pose[2];
    const float t1 = rho * cosf(alpha) + u_r * cosf(beta);
    const float t2 = rho * sinf(alpha) + u_r * sinf(beta);
    const float rho_new = sqrtf(t1 * t1 + t2 * t2);
    step->pose[2] = ekf_slam_wrap_angle(beta + u_beta);
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) step->G[r][c] = 0.0f;
        step->V[r][0] = step->V[r][1] = 0.0f;
    }
    if (rho_new < SINGULAR_RADIUS_MM) {
        /* docs/thesis.md 5.5 singularity guard: r_alpha undefined, keep it, G = I. */
        step->pose[0] = rho_new;
        step->pose[1] = alpha;
        step->G[0][0] = step->G[1][1] = step->G[2][2] = 1.0f;
        step->V[0][0] = 1.0f;
        step->V[2][1] = 1.0f;
        return;
    }
    step->pose[0] = rho_new;
    step->pose[1] = atan2f(t2, t1);
    const float d = beta - alpha;
    const float cos_d = cosf(d);
    const float sin_d = sinf(d);
    const float rho_new_sq = rho_new * rho_new;
    step->G[0][0] = (rho + u_r * cos_d) / rho_new;
    step->G[0][1] = rho * u_r * sin_d / rho_new;
    step->G[0][2] = -(rho * u_r * sin_d) / rho_new;
    step->G[1][0] = -(u_r * sin_d) / rho_new_sq;
    step->G[1][1] = rho * (rho + u_r * cos_d) / rho_new_sq;
    step->G[1][2] = u_r * (u_r + rho * cos_d) / rho_new_sq;
    step->G[2][2] = 1.0f;
    step->V[0][0] = (u_r + rho * cos_d) / rho_new;
    step->V[1][0] = rho * sin_d / rho_new_sq;
    step->V[2][1] = 1.0f;
}

static void landmark_to_cylindrical(const float* landmark, uint32_t p, float cyl[3]) {
    if (p == EKF_SLAM_CYLINDRICAL) {
        cyl[0] = landmark[0];
        cyl[1] = landmark[1];
    } else {
        cyl[0] = sqrtf(landmark[0] * landmark[0] + landmark[1] * landmark[1]);
        cyl[1] = atan2f(landmark[1], landmark[0]);
    }
    cyl[2] = landmark[2];
}

struct measurement_prediction {
    float z[3];
    float h[3][6];
    int degenerate;
};

/* Expected measurement [eq 4.6-4.10] and its 3x6 Jacobian [eq 4.36-4.53]. */
static void predict_measurement(const float pose[3], const float* landmark, uint32_t p,
                                struct measurement_prediction* out) {
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 6; ++c) out->h[r][c] = 0.0f;
    out->degenerate = 0;
    const float rho = pose[0];
    const float cos_a = cosf(pose[1]);
    const float sin_a = sinf(pose[1]);
    float lx, ly, cos_k = 0.0f, sin_k = 0.0f;
    if (p == EKF_SLAM_CYLINDRICAL) {
        cos_k = cosf(landmark[1]);
        sin_k = sinf(landmark[1]);
        lx = landmark[0] * cos_k;
        ly = landmark[0] * sin_k;
    } else {
        lx = landmark[0];
        ly = landmark[1];
    }
    const float dx = lx - rho * cos_a;
    const float dy = ly - rho * sin_a;
    const float q = dx * dx + dy * dy;
    const float s = sqrtf(q);
    out->z[0] = s;
    out->z[1] = ekf_slam_wrap_angle(atan2f(dy, dx) - pose[2]);
    out->z[2] = landmark[2];
    if (s < DEGENERATE_DISTANCE_MM) {
        out->degenerate = 1;
        return;
    }
    out->h[0][0] = -(dx * cos_a + dy * sin_a) / s;
    out->h[0][1] = rho * (dx * sin_a - dy * cos_a) / s;
    out->h[1][0] = (dy * cos_a - dx * sin_a) / q;
    out->h[1][1] = -(rho * (dx * cos_a + dy * sin_a)) / q;
    out->h[1][2] = -1.0f;
    if (p == EKF_SLAM_CYLINDRICAL) {
        out->h[0][3] = (dx * cos_k + dy * sin_k) / s;
        out->h[0][4] = landmark[0] * (dy * cos_k - dx * sin_k) / s;
        out->h[1][3] = (dx * sin_k - dy * cos_k) / q;
        out->h[1][4] = landmark[0] * (dx * cos_k + dy * sin_k) / q;
    } else {
        out->h[0][3] = dx / s;
        out->h[0][4] = dy / s;
        out->h[1][3] = -dy / q;
        out->h[1][4] = dx / q;
    }
    out->h[2][5] = 1.0f;
}

struct inverse_measurement {
    float landmark[3];
    float Jr[3][3];
    float Jz[3][3];
    int degenerate;
};

/* New landmark from the inverse measurement model [eq 4.59-4.63] with its Jacobians. */
static void inverse_measurement(const float pose[3], const struct ekf_slam_observation* z, uint32_t p,
                                struct inverse_measurement* out) {
    out->degenerate = 0;
    const float cos_a = cosf(pose[1]);
    const float sin_a = sinf(pose[1]);
    const float phi = pose[2] + z->z_alpha;
    const float cos_p = cosf(phi);
    const float sin_p = sinf(phi);
    const float xk = pose[0] * cos_a + z->z_r * cos_p;
    const float yk = pose[0] * sin_a + z->z_r * sin_p;
    const float dx_dpose[3] = {cos_a, -(pose[0] * sin_a), -(z->z_r * sin_p)};
    const float dy_dpose[3] = {sin_a, pose[0] * cos_a, z->z_r * cos_p};
    const float dx_dz[3] = {cos_p, -(z->z_r * sin_p), 0.0f};
    const float dy_dz[3] = {sin_p, z->z_r * cos_p, 0.0f};
    for (int c = 0; c < 3; ++c) {
        out->Jr[2][c] = 0.0f;
        out->Jz[2][c] = 0.0f;
    }
    out->Jz[2][2] = 1.0f;
    out->landmark[2] = z->z_z;
    if (p == EKF_SLAM_CARTESIAN) {
        out->landmark[0] = xk;
        out->landmark[1] = yk;
        for (int c = 0; c < 3; ++c) {
            out->Jr[0][c] = dx_dpose[c];
            out->Jr[1][c] = dy_dpose[c];
            out->Jz[0][c] = dx_dz[c];
            out->Jz[1][c] = dy_dz[c];
        }
        return;
    }
    const float kr_sq = xk * xk + yk * yk;
    const float kr = sqrtf(kr_sq);
    out->landmark[0] = kr;
    out->landmark[1] = atan2f(yk, xk);
    if (kr < DEGENERATE_DISTANCE_MM) {
        out->degenerate = 1;
        for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 3; ++c) out->Jr[r][c] = out->Jz[r][c] = 0.0f;
        return;
    }
    for (int c = 0; c < 3; ++c) {
        out->Jr[0][c] = (xk * dx_dpose[c] + yk * dy_dpose[c]) / kr;
        out->Jr[1][c] = (xk * dy_dpose[c] - yk * dx_dpose[c]) / kr_sq;
        out->Jz[0][c] = (xk * dx_dz[c] + yk * dy_dz[c]) / kr;
        out->Jz[1][c] = (xk * dy_dz[c] - yk * dx_dz[c]) / kr_sq;
    }
}

/* ---- filter (ekf.cpp) ---- */

static int finite_nonneg(float v) { return isfinite(v) && v >= 0.0f; }
static int finite_pos(float v) { return isfinite(v) && v > 0.0f; }

int ekf_slam_init(struct ekf_slam* ekf, const struct ekf_slam_config* config, uint32_t* store,
                  struct ekf_slam_engine engine, const char** bad_field) {
    const char* bad = NULL;
    const struct ekf_slam_config* p = config;
    if (p->max_landmarks < 1u || p->max_landmarks > EKF_SLAM_MAX_LANDMARKS)
        bad = "max_landmarks (allowed 1 .. 100)";
    else if (p->parametrisation != EKF_SLAM_CYLINDRICAL && p->parametrisation != EKF_SLAM_CARTESIAN)
        bad = "parametrisation (allowed 0 cylindrical, 1 cartesian)";
    else if (!finite_pos(p->gate) || !finite_pos(p->new_landmark_threshold) || p->gate > p->new_landmark_threshold)
        bad = "gate / new_landmark_threshold (allowed 0 < gate <= new_landmark_threshold)";
    else if (!finite_nonneg(p->k1) || !finite_nonneg(p->k2) || !finite_nonneg(p->k3) || !finite_nonneg(p->k4))
        bad = "k1..k4 (allowed finite >= 0)";
    else if (!finite_pos(p->sigma_range_mm) || !finite_pos(p->sigma_bearing_rad) || !finite_pos(p->sigma_height_mm))
        bad = "sigma_range_mm / sigma_bearing_rad / sigma_height_mm (allowed finite > 0)";
    else if (!finite_nonneg(p->cell_range_mm) || !finite_nonneg(p->cell_height_mm) ||
             !finite_nonneg(p->cell_angle_deg) || p->cell_angle_deg > 360.0f)
        bad = "cell_range_mm / cell_height_mm / cell_angle_deg (allowed finite >= 0, angle <= 360)";
    else if (store == NULL || engine.run == NULL)
        bad = "store / engine (missing)";
    if (bad_field) *bad_field = bad;
    if (bad) return EKF_SLAM_ERR_CONFIG;

    memset(ekf, 0, sizeof *ekf);
    ekf->config = *config;
    ekf->engine = engine;
    ekf->store = store;
    ekf->capacity = 3u + 3u * config->max_landmarks;
    memset(store, 0, sizeof(uint32_t) * ekf_slam_store_words(ekf->capacity));
    /* The reference converts the double keys; these products and quotients are evaluated in double
     * there too (a product of two floats is exact in double, the angle's is not). */
    ekf->q_diag[0] = (float)((double)config->sigma_range_mm * (double)config->sigma_range_mm);
    ekf->q_diag[1] = (float)((double)config->sigma_bearing_rad * (double)config->sigma_bearing_rad);
    ekf->q_diag[2] = (float)((double)config->sigma_height_mm * (double)config->sigma_height_mm);
    ekf->cell_half[0] = (float)((double)config->cell_range_mm / 2);
    ekf->cell_half[1] = (float)((double)config->cell_angle_deg / 2 * 3.14159265358979323846 / 180);
    ekf->cell_half[2] = (float)((double)config->cell_height_mm / 2);
    return EKF_SLAM_OK;
}

uint32_t ekf_slam_state_size(const struct ekf_slam* ekf) { return 3u + 3u * ekf->landmark_count; }
float ekf_slam_mean(const struct ekf_slam* ekf, uint32_t index) { return mean_at(ekf, index); }
float ekf_slam_sigma(const struct ekf_slam* ekf, uint32_t r, uint32_t c) { return sigma_at(ekf, r, c); }

static void current_pose(const struct ekf_slam* ekf, float pose[3]) {
    for (uint32_t i = 0; i < 3u; ++i) pose[i] = mean_at(ekf, i);
}

static void current_landmark(const struct ekf_slam* ekf, uint32_t slot, float landmark[3]) {
    for (uint32_t k = 0; k < 3u; ++k) landmark[k] = mean_at(ekf, 3u + 3u * slot + k);
}

void ekf_slam_landmark_xyz(const struct ekf_slam* ekf, uint32_t slot, float xyz[3]) {
    float landmark[3];
    current_landmark(ekf, slot, landmark);
    if (ekf->config.parametrisation == EKF_SLAM_CYLINDRICAL) {
        xyz[0] = landmark[0] * cosf(landmark[1]);
        xyz[1] = landmark[0] * sinf(landmark[1]);
    } else {
        xyz[0] = landmark[0];
        xyz[1] = landmark[1];
    }
    xyz[2] = landmark[2];
}

static int run_engine(struct ekf_slam* ekf, struct ekf_slam_engine_command* command) {
    command->capacity = ekf->capacity;
    command->size = ekf_slam_state_size(ekf);
    ekf->engine_operations++;
    return ekf->engine.run(ekf->engine.context, command) == 0 ? EKF_SLAM_OK : EKF_SLAM_ERR_ENGINE;
}

static void clear_command(struct ekf_slam_engine_command* command, uint32_t op) {
    memset(command, 0, sizeof *command);
    command->op = op;
}

int ekf_slam_predict(struct ekf_slam* ekf, float u_r, float u_beta) {
    if (!isfinite(u_r) || !isfinite(u_beta)) return EKF_SLAM_ERR_INPUT;
    float pose[3];
    current_pose(ekf, pose);
    struct motion_step step;
    motion_model(pose, u_r, u_beta, &step);
    for (uint32_t i = 0; i < 3u; ++i) set_mean(ekf, i, step.pose[i]);

    /* M_t [eq 4.33]. */
    const float ur2 = u_r * u_r;
    const float ub2 = u_beta * u_beta;
    const float m_disp = ekf->config.k1 * ur2 + ekf->config.k2 * ub2;
    const float m_head = ekf->config.k3 * ur2 + ekf->config.k4 * ub2;

    /* Sigma_RR <- G Sigma_RR G^T + V M V^T (efficient form of eq 4.34). */
    float gs[3][3];
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
            float acc = 0.0f;
            for (int k = 0; k < 3; ++k) acc += step.G[r][k] * sigma_at(ekf, (uint32_t)k, (uint32_t)c);
            gs[r][c] = acc;
        }
    for (int r = 0; r < 3; ++r)
        for (int c = r; c < 3; ++c) {
            float acc = 0.0f;
            for (int k = 0; k < 3; ++k) acc += gs[r][k] * step.G[c][k];
            acc += step.V[r][0] * m_disp * step.V[c][0] + step.V[r][1] * m_head * step.V[c][1];
            set_sigma(ekf, (uint32_t)r, (uint32_t)c, acc);
        }
    /* Sigma_RL <- G Sigma_RL over the used columns: the engine's PREDICT. */
    struct ekf_slam_engine_command command;
    clear_command(&command, EKF_SLAM_OP_PREDICT);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) command.m[r][c] = step.G[r][c];
    return run_engine(ekf, &command);
}

/* Psi = h Sigma_cc h^T + Q over the 6 relevant columns [eq 4.54-4.57]. */
static void innovation_covariance(const struct ekf_slam* ekf, uint32_t slot, const struct measurement_prediction* pred,
                                  float psi[3][3]) {
    const uint32_t cols[6] = {0u, 1u, 2u, 3u + 3u * slot, 4u + 3u * slot, 5u + 3u * slot};
    float sht[6][3];
    for (int m = 0; m < 6; ++m)
        for (int b = 0; b < 3; ++b) {
            float acc = 0.0f;
            for (int p = 0; p < 6; ++p) acc += sigma_at(ekf, cols[m], cols[p]) * pred->h[b][p];
            sht[m][b] = acc;
        }
    for (int a = 0; a < 3; ++a)
        for (int b = a; b < 3; ++b) {
            float acc = 0.0f;
            for (int m = 0; m < 6; ++m) acc += pred->h[a][m] * sht[m][b];
            if (a == b) acc += ekf->q_diag[a];
            psi[a][b] = acc;
            psi[b][a] = acc;
        }
}

/* Explicit cofactors; false unless positive definite enough to invert. */
/* Not const: C99 cannot pass float[3][3] to const float[3][3] without a cast. */
static int invert_symmetric3(float m[3][3], float inv[3][3]) {
    const float c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1];
    const float c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2];
    const float c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
    const float det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
    if (!(det > 0.0f) || !isfinite(det) || !(m[0][0] > 0.0f)) return 0;
    const float inv_det = 1.0f / det;
    const float c11 = m[0][0] * m[2][2] - m[0][2] * m[2][0];
    const float c12 = m[0][2] * m[1][0] - m[0][0] * m[1][2];
    const float c22 = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    inv[0][0] = c00 * inv_det;
    inv[0][1] = inv[1][0] = c01 * inv_det;
    inv[0][2] = inv[2][0] = c02 * inv_det;
    inv[1][1] = c11 * inv_det;
    inv[1][2] = inv[2][1] = c12 * inv_det;
    inv[2][2] = c22 * inv_det;
    return 1;
}

static void innovation(const struct ekf_slam_observation* z, const struct measurement_prediction* pred, float nu[3]) {
    nu[0] = z->z_r - pred->z[0];
    nu[1] = ekf_slam_wrap_angle(z->z_alpha - pred->z[1]);
    nu[2] = z->z_z - pred->z[2];
}

/* Pi = nu^T Psi^-1 nu [eq 4.58]. */
static float mahalanobis(const struct ekf_slam_observation* z, const struct measurement_prediction* pred,
                         float psi_inv[3][3]) {
    float nu[3];
    innovation(z, pred, nu);
    float acc = 0.0f;
    for (int a = 0; a < 3; ++a) {
        float row = 0.0f;
        for (int b = 0; b < 3; ++b) row += psi_inv[a][b] * nu[b];
        acc += nu[a] * row;
    }
    return acc;
}

static void predict_landmark(const struct ekf_slam* ekf, uint32_t slot, struct measurement_prediction* pred) {
    float pose[3], landmark[3];
    current_pose(ekf, pose);
    current_landmark(ekf, slot, landmark);
    predict_measurement(pose, landmark, ekf->config.parametrisation, pred);
}

/* Kalman update with landmark `slot` [eq 4.64-4.66]: 1 done, 0 degenerate, or an error status. */
static int kalman_update(struct ekf_slam* ekf, uint32_t slot, const struct ekf_slam_observation* z) {
    struct measurement_prediction pred;
    predict_landmark(ekf, slot, &pred);
    if (pred.degenerate) return 0;
    float psi[3][3];
    struct ekf_slam_engine_command command;
    clear_command(&command, EKF_SLAM_OP_UPDATE);
    innovation_covariance(ekf, slot, &pred, psi);
    if (!invert_symmetric3(psi, command.psi_inv)) return 0;
    command.slot = slot;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 6; ++c) command.m[r][c] = pred.h[r][c];
    innovation(z, &pred, command.nu);
    const int status = run_engine(ekf, &command);
    if (status != EKF_SLAM_OK) return status;
    /* Keep the angles in (-pi, pi]: r_alpha, r_beta and the cylindrical k_alpha. */
    set_mean(ekf, 1u, ekf_slam_wrap_angle(mean_at(ekf, 1u)));
    set_mean(ekf, 2u, ekf_slam_wrap_angle(mean_at(ekf, 2u)));
    if (ekf->config.parametrisation == EKF_SLAM_CYLINDRICAL)
        for (uint32_t s = 0; s < ekf->landmark_count; ++s)
            set_mean(ekf, 4u + 3u * s, ekf_slam_wrap_angle(mean_at(ekf, 4u + 3u * s)));
    return 1;
}

/* Appends a landmark (docs/thesis.md 5.7, landmark_init = inverse_jacobian): Sigma_LX = Jr Sigma_RX by the
 * engine, Sigma_LL = Jr Sigma_RR Jr^T + Jz Q Jz^T here. The caller checked it is not degenerate. */
static int add_landmark(struct ekf_slam* ekf, const struct inverse_measurement* inv) {
    const uint32_t slot = ekf->landmark_count;
    const uint32_t base = 3u + 3u * slot;
    for (uint32_t k = 0; k < 3u; ++k) set_mean(ekf, base + k, inv->landmark[k]);
    struct ekf_slam_engine_command command;
    clear_command(&command, EKF_SLAM_OP_ADD_LANDMARK);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) command.m[r][c] = inv->Jr[r][c];
    const int status = run_engine(ekf, &command); /* SIZE = the old n: rows n..n+2 are written */
    if (status != EKF_SLAM_OK) return status;
    for (int r = 0; r < 3; ++r)
        for (int c = r; c < 3; ++c) {
            float acc = 0.0f;
            for (int k = 0; k < 3; ++k) acc += sigma_at(ekf, base + (uint32_t)r, (uint32_t)k) * inv->Jr[c][k];
            for (int k = 0; k < 3; ++k) acc += inv->Jz[r][k] * ekf->q_diag[k] * inv->Jz[c][k];
            set_sigma(ekf, base + (uint32_t)r, base + (uint32_t)c, acc);
        }
    ekf->updates[slot] = 0;
    ekf->landmark_count++;
    return EKF_SLAM_OK;
}

/* docs/thesis.md 5.8: the first landmark whose cell (centred on it, map cylindrical) holds the candidate. */
static int blocking_cell_landmark(const struct ekf_slam* ekf, const float candidate[3]) {
    float cand[3];
    landmark_to_cylindrical(candidate, ekf->config.parametrisation, cand);
    for (uint32_t s = 0; s < ekf->landmark_count; ++s) {
        float landmark[3], other[3];
        current_landmark(ekf, s, landmark);
        landmark_to_cylindrical(landmark, ekf->config.parametrisation, other);
        if (fabsf(cand[0] - other[0]) <= ekf->cell_half[0] &&
            fabsf(ekf_slam_wrap_angle(cand[1] - other[1])) <= ekf->cell_half[1] &&
            fabsf(cand[2] - other[2]) <= ekf->cell_half[2])
            return (int)s;
    }
    return -1;
}

void ekf_slam_set_associator(struct ekf_slam* ekf, struct ekf_slam_associator associator) {
    ekf->associator = associator;
}

/* slam.accelerate = association: the unit's rows (the same prediction and innovation the software
 * path computes), its run, its best landmark. */
/* noinline: kept out of ekf_slam_update, whose software loop then compiles as before. */
__attribute__((noinline)) static int associate_in_unit(struct ekf_slam* ekf, const struct ekf_slam_observation* z,
                                                       int* best, float* best_pi) {
    for (uint32_t i = 0; i < ekf->landmark_count; ++i) {
        struct measurement_prediction pred;
        struct ekf_slam_association_row row;
        /* predict_landmark's body: a second call site would stop GCC inlining it into the software loop. */
        float pose[3], landmark[3];
        current_pose(ekf, pose);
        current_landmark(ekf, i, landmark);
        predict_measurement(pose, landmark, ekf->config.parametrisation, &pred);
        memcpy(row.h, pred.h, sizeof row.h);
        row.skip = (uint32_t)pred.degenerate;
        innovation(z, &pred, row.nu);
        ekf->associator.load_row(ekf->associator.context, i, &row);
    }
    struct ekf_slam_association_result result;
    if (ekf->associator.run(ekf->associator.context, ekf->capacity, ekf_slam_state_size(ekf), ekf->q_diag, &result) !=
        0)
        return EKF_SLAM_ERR_ENGINE;
    *best = result.best;
    *best_pi = result.best_pi;
    return EKF_SLAM_OK;
}

static int observation_valid(const struct ekf_slam_observation* z) {
    return isfinite(z->z_r) && isfinite(z->z_alpha) && isfinite(z->z_z) && z->z_r >= 0.0f;
}

int ekf_slam_update(struct ekf_slam* ekf, const struct ekf_slam_observation* observations, uint32_t count,
                    struct ekf_slam_outcome* outcomes, uint32_t* bad_index) {
    for (uint32_t j = 0; j < count; ++j)
        if (!observation_valid(&observations[j])) {
            if (bad_index) *bad_index = j;
            return EKF_SLAM_ERR_INPUT;
        }
    const float gate = ekf->config.gate;
    const float new_threshold = ekf->config.new_landmark_threshold;
    for (uint32_t j = 0; j < count; ++j) {
        const struct ekf_slam_observation* z = &observations[j];
        struct ekf_slam_outcome* out = &outcomes[j];
        out->kind = EKF_SLAM_DROPPED_DEGENERATE;
        out->landmark = -1;
        out->mahalanobis = 0.0f;
        /* Steps 1-3 of docs/thesis.md 5.6: Pi_i for every landmark, argmin, ties to the lower index. */
        int best = -1;
        float best_pi = INFINITY;
        if (ekf->associator.run != NULL) {
            const int status = associate_in_unit(ekf, z, &best, &best_pi);
            if (status != EKF_SLAM_OK) return status;
        } else {
            for (uint32_t i = 0; i < ekf->landmark_count; ++i) {
                struct measurement_prediction pred;
                predict_landmark(ekf, i, &pred);
                if (pred.degenerate) continue;
                float psi[3][3], psi_inv[3][3];
                innovation_covariance(ekf, i, &pred, psi);
                if (!invert_symmetric3(psi, psi_inv)) continue;
                const float pi = mahalanobis(z, &pred, psi_inv);
                if (pi < best_pi) {
                    best_pi = pi;
                    best = (int)i;
                }
            }
        }
        if (best >= 0 && best_pi <= new_threshold) {
            out->mahalanobis = best_pi;
            if (best_pi > gate) {
                out->kind = EKF_SLAM_DROPPED_AMBIGUOUS;
                out->landmark = best;
                ekf->stats.dropped_ambiguous++;
                continue;
            }
            const int done = kalman_update(ekf, (uint32_t)best, z);
            if (done < 0) return done;
            if (done) {
                out->kind = EKF_SLAM_MATCHED;
                out->landmark = best;
                ekf->stats.matched++;
                ekf->updates[best]++;
            } else {
                ekf->stats.dropped_degenerate++;
            }
            continue;
        }
        out->mahalanobis = new_threshold;
        float pose[3];
        current_pose(ekf, pose);
        struct inverse_measurement candidate;
        inverse_measurement(pose, z, ekf->config.parametrisation, &candidate);
        const int blocker = candidate.degenerate ? -1 : blocking_cell_landmark(ekf, candidate.landmark);
        if (candidate.degenerate) {
            ekf->stats.dropped_degenerate++;
        } else if (blocker >= 0) {
            out->kind = EKF_SLAM_DROPPED_BY_CELL;
            out->landmark = blocker;
            ekf->stats.dropped_by_cell++;
        } else if (ekf->landmark_count >= ekf->config.max_landmarks) {
            out->kind = EKF_SLAM_DROPPED_FULL;
            ekf->stats.dropped_full++;
        } else {
            const int status = add_landmark(ekf, &candidate);
            if (status != EKF_SLAM_OK) return status;
            out->kind = EKF_SLAM_NEW;
            out->landmark = (int32_t)ekf->landmark_count - 1;
            ekf->stats.added++;
        }
    }
    return EKF_SLAM_OK;
}

struct ekf_slam_observation ekf_slam_camera_point_to_observation(float x, float y, float z, float forward_mm,
                                                                 float left_mm, float height_mm) {
    const float forward = z + forward_mm;
    const float left = -x + left_mm;
    struct ekf_slam_observation obs;
    obs.z_r = sqrtf(forward * forward + left * left);
    obs.z_alpha = atan2f(left, forward);
    obs.z_z = -y + height_mm;
    return obs;
}
