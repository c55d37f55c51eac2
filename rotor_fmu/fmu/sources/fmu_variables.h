/* The FMU variable table (rotor_fmu/fmu/variables.py) as C. GENERATED: do not edit;
 * `python -m rotor_fmu.fmu.variables` writes it again. */
#ifndef ROTOR_FMU_VARIABLES_H
#define ROTOR_FMU_VARIABLES_H

#include <math.h>

#define RF_MODEL_NAME "AutorotatingRotorNative"
#define RF_GUID "{7e8b0b2c-ee5d-7a50-4a39-6128117b7498}"
#define RF_N_VARIABLES 75
#define RF_N_INPUTS 9
#define RF_N_PARAMETERS 29
#define RF_N_OUTPUTS 37
#define RF_DEFAULT_STOP_TIME_S 100.0
#define RF_DEFAULT_STEP_S 0.01

/* value references */
enum rf_vr {
    RF_VR_theta0 = 0, /* input Real deg */
    RF_VR_B1 = 1, /* input Real deg */
    RF_VR_A1 = 2, /* input Real deg */
    RF_VR_alpha_s = 3, /* input Real deg */
    RF_VR_V = 4, /* input Real ft/s */
    RF_VR_rho = 5, /* input Real slug/ft3 */
    RF_VR_speed_of_sound = 6, /* input Real ft/s */
    RF_VR_p_hub = 7, /* input Real rad/s */
    RF_VR_q_hub = 8, /* input Real rad/s */
    RF_VR_rotor_radius_ft = 9, /* parameter Real ft */
    RF_VR_rotor_blades = 10, /* parameter Integer  */
    RF_VR_rotor_chord_ft = 11, /* parameter Real ft */
    RF_VR_rotor_twist_deg = 12, /* parameter Real deg */
    RF_VR_rotor_cutout_ft = 13, /* parameter Real ft */
    RF_VR_rotor_hinge_offset_ft = 14, /* parameter Real ft */
    RF_VR_rotor_blade_weight_moment_lbft = 15, /* parameter Real lbf.ft */
    RF_VR_rotor_flap_inertia_slugft2 = 16, /* parameter Real slug.ft2 */
    RF_VR_rotor_polar_inertia_slugft2 = 17, /* parameter Real slug.ft2 */
    RF_VR_rotor_tip_loss = 18, /* parameter Real 1 */
    RF_VR_airfoil_table = 19, /* parameter String  */
    RF_VR_airfoil_lift_slope_per_rad = 20, /* parameter Real 1/rad */
    RF_VR_airfoil_drag = 21, /* parameter Real 1 */
    RF_VR_inflow_model = 22, /* parameter String  */
    RF_VR_inflow_relaxation_time_s = 23, /* parameter Real s */
    RF_VR_numerics_elements = 24, /* parameter Integer  */
    RF_VR_criteria_initial_rpm = 25, /* parameter Real rpm */
    RF_VR_criteria_dt_s = 26, /* parameter Real s */
    RF_VR_criteria_flap_limit_deg = 27, /* parameter Real deg */
    RF_VR_criteria_flap_check = 28, /* parameter String  */
    RF_VR_criteria_flap_hard_limit_deg = 29, /* parameter Real deg */
    RF_VR_criteria_steady_rpm_band = 30, /* parameter Real rpm */
    RF_VR_criteria_steady_window_s = 31, /* parameter Real s */
    RF_VR_criteria_t_max_s = 32, /* parameter Real s */
    RF_VR_criteria_min_rpm = 33, /* parameter Real rpm */
    RF_VR_criteria_max_rpm = 34, /* parameter Real rpm */
    RF_VR_stop_at_verdict = 35, /* parameter Boolean  */
    RF_VR_clamp_mach = 36, /* parameter Boolean  */
    RF_VR_hub_motion = 37, /* parameter Boolean  */
    RF_VR_Omega = 38, /* output Real rad/s */
    RF_VR_rpm = 39, /* output Real rpm */
    RF_VR_azimuth = 40, /* output Real deg */
    RF_VR_thrust = 41, /* output Real lbf */
    RF_VR_thrust_avg = 42, /* output Real lbf */
    RF_VR_lift = 43, /* output Real lbf */
    RF_VR_drag = 44, /* output Real lbf */
    RF_VR_lift_to_drag = 45, /* output Real 1 */
    RF_VR_torque = 46, /* output Real lbf.ft */
    RF_VR_torque_avg = 47, /* output Real lbf.ft */
    RF_VR_power = 48, /* output Real hp */
    RF_VR_mu = 49, /* output Real 1 */
    RF_VR_lambda = 50, /* output Real 1 */
    RF_VR_CT = 51, /* output Real 1 */
    RF_VR_beta_1 = 52, /* output Real deg */
    RF_VR_beta_max = 53, /* output Real deg */
    RF_VR_beta_min = 54, /* output Real deg */
    RF_VR_a0 = 55, /* output Real deg */
    RF_VR_a1 = 56, /* output Real deg */
    RF_VR_b1 = 57, /* output Real deg */
    RF_VR_hub_Fx = 58, /* output Real lbf */
    RF_VR_hub_Fy = 59, /* output Real lbf */
    RF_VR_hub_Fz = 60, /* output Real lbf */
    RF_VR_hub_Mx = 61, /* output Real lbf.ft */
    RF_VR_hub_My = 62, /* output Real lbf.ft */
    RF_VR_hub_Mz = 63, /* output Real lbf.ft */
    RF_VR_steady = 64, /* output Boolean  */
    RF_VR_diverged = 65, /* output Boolean  */
    RF_VR_verdict = 66, /* output Integer  */
    RF_VR_mach_clamped = 67, /* output Integer  */
    RF_VR_thrust_step = 68, /* output Real lbf */
    RF_VR_hub_Fx_step = 69, /* output Real lbf */
    RF_VR_hub_Fy_step = 70, /* output Real lbf */
    RF_VR_hub_Fz_step = 71, /* output Real lbf */
    RF_VR_hub_Mx_step = 72, /* output Real lbf.ft */
    RF_VR_hub_My_step = 73, /* output Real lbf.ft */
    RF_VR_hub_Mz_step = 74, /* output Real lbf.ft */
};

/* verdict codes of the `verdict` output (seed sec. 3.1) */
enum rf_verdict {
    RF_VERDICT_RUNNING = 0,
    RF_VERDICT_STEADY = 1,
    RF_VERDICT_FLAP_DIVERGENCE = 2,
    RF_VERDICT_ROTOR_STALL = 3,
    RF_VERDICT_OVERSPEED = 4,
    RF_VERDICT_TIMEOUT = 5,
};

typedef enum { RF_REAL, RF_INTEGER, RF_BOOLEAN, RF_STRING } rf_type;
typedef enum { RF_INPUT, RF_PARAMETER, RF_OUTPUT } rf_causality;

typedef struct {
    const char *name;
    rf_type type;
    rf_causality causality;
    const char *unit; /* "" when none */
    double low, high; /* inputs: the allowed range (high inclusive; INFINITY: none) */
    int low_inclusive;
} rf_variable;

static const rf_variable RF_VARIABLES[RF_N_VARIABLES] = {
    {"theta0", RF_REAL, RF_INPUT, "deg", -90.0, 90.0, 1},
    {"B1", RF_REAL, RF_INPUT, "deg", -90.0, 90.0, 1},
    {"A1", RF_REAL, RF_INPUT, "deg", -90.0, 90.0, 1},
    {"alpha_s", RF_REAL, RF_INPUT, "deg", -90.0, 90.0, 1},
    {"V", RF_REAL, RF_INPUT, "ft/s", 0.0, INFINITY, 1},
    {"rho", RF_REAL, RF_INPUT, "slug/ft3", 0.0, INFINITY, 0},
    {"speed_of_sound", RF_REAL, RF_INPUT, "ft/s", 0.0, INFINITY, 0},
    {"p_hub", RF_REAL, RF_INPUT, "rad/s", -10.0, 10.0, 1},
    {"q_hub", RF_REAL, RF_INPUT, "rad/s", -10.0, 10.0, 1},
    {"rotor.radius_ft", RF_REAL, RF_PARAMETER, "ft", -INFINITY, INFINITY, 1},
    {"rotor.blades", RF_INTEGER, RF_PARAMETER, "", -INFINITY, INFINITY, 1},
    {"rotor.chord_ft", RF_REAL, RF_PARAMETER, "ft", -INFINITY, INFINITY, 1},
    {"rotor.twist_deg", RF_REAL, RF_PARAMETER, "deg", -INFINITY, INFINITY, 1},
    {"rotor.cutout_ft", RF_REAL, RF_PARAMETER, "ft", -INFINITY, INFINITY, 1},
    {"rotor.hinge_offset_ft", RF_REAL, RF_PARAMETER, "ft", -INFINITY, INFINITY, 1},
    {"rotor.blade_weight_moment_lbft", RF_REAL, RF_PARAMETER, "lbf.ft", -INFINITY, INFINITY, 1},
    {"rotor.flap_inertia_slugft2", RF_REAL, RF_PARAMETER, "slug.ft2", -INFINITY, INFINITY, 1},
    {"rotor.polar_inertia_slugft2", RF_REAL, RF_PARAMETER, "slug.ft2", -INFINITY, INFINITY, 1},
    {"rotor.tip_loss", RF_REAL, RF_PARAMETER, "1", -INFINITY, INFINITY, 1},
    {"airfoil.table", RF_STRING, RF_PARAMETER, "", -INFINITY, INFINITY, 1},
    {"airfoil.lift_slope_per_rad", RF_REAL, RF_PARAMETER, "1/rad", -INFINITY, INFINITY, 1},
    {"airfoil.drag", RF_REAL, RF_PARAMETER, "1", -INFINITY, INFINITY, 1},
    {"inflow.model", RF_STRING, RF_PARAMETER, "", -INFINITY, INFINITY, 1},
    {"inflow.relaxation_time_s", RF_REAL, RF_PARAMETER, "s", -INFINITY, INFINITY, 1},
    {"numerics.elements", RF_INTEGER, RF_PARAMETER, "", -INFINITY, INFINITY, 1},
    {"criteria.initial_rpm", RF_REAL, RF_PARAMETER, "rpm", -INFINITY, INFINITY, 1},
    {"criteria.dt_s", RF_REAL, RF_PARAMETER, "s", -INFINITY, INFINITY, 1},
    {"criteria.flap_limit_deg", RF_REAL, RF_PARAMETER, "deg", -INFINITY, INFINITY, 1},
    {"criteria.flap_check", RF_STRING, RF_PARAMETER, "", -INFINITY, INFINITY, 1},
    {"criteria.flap_hard_limit_deg", RF_REAL, RF_PARAMETER, "deg", -INFINITY, INFINITY, 1},
    {"criteria.steady_rpm_band", RF_REAL, RF_PARAMETER, "rpm", -INFINITY, INFINITY, 1},
    {"criteria.steady_window_s", RF_REAL, RF_PARAMETER, "s", -INFINITY, INFINITY, 1},
    {"criteria.t_max_s", RF_REAL, RF_PARAMETER, "s", -INFINITY, INFINITY, 1},
    {"criteria.min_rpm", RF_REAL, RF_PARAMETER, "rpm", -INFINITY, INFINITY, 1},
    {"criteria.max_rpm", RF_REAL, RF_PARAMETER, "rpm", -INFINITY, INFINITY, 1},
    {"stop_at_verdict", RF_BOOLEAN, RF_PARAMETER, "", -INFINITY, INFINITY, 1},
    {"clamp_mach", RF_BOOLEAN, RF_PARAMETER, "", -INFINITY, INFINITY, 1},
    {"hub_motion", RF_BOOLEAN, RF_PARAMETER, "", -INFINITY, INFINITY, 1},
    {"Omega", RF_REAL, RF_OUTPUT, "rad/s", -INFINITY, INFINITY, 1},
    {"rpm", RF_REAL, RF_OUTPUT, "rpm", -INFINITY, INFINITY, 1},
    {"azimuth", RF_REAL, RF_OUTPUT, "deg", -INFINITY, INFINITY, 1},
    {"thrust", RF_REAL, RF_OUTPUT, "lbf", -INFINITY, INFINITY, 1},
    {"thrust_avg", RF_REAL, RF_OUTPUT, "lbf", -INFINITY, INFINITY, 1},
    {"lift", RF_REAL, RF_OUTPUT, "lbf", -INFINITY, INFINITY, 1},
    {"drag", RF_REAL, RF_OUTPUT, "lbf", -INFINITY, INFINITY, 1},
    {"lift_to_drag", RF_REAL, RF_OUTPUT, "1", -INFINITY, INFINITY, 1},
    {"torque", RF_REAL, RF_OUTPUT, "lbf.ft", -INFINITY, INFINITY, 1},
    {"torque_avg", RF_REAL, RF_OUTPUT, "lbf.ft", -INFINITY, INFINITY, 1},
    {"power", RF_REAL, RF_OUTPUT, "hp", -INFINITY, INFINITY, 1},
    {"mu", RF_REAL, RF_OUTPUT, "1", -INFINITY, INFINITY, 1},
    {"lambda", RF_REAL, RF_OUTPUT, "1", -INFINITY, INFINITY, 1},
    {"CT", RF_REAL, RF_OUTPUT, "1", -INFINITY, INFINITY, 1},
    {"beta_1", RF_REAL, RF_OUTPUT, "deg", -INFINITY, INFINITY, 1},
    {"beta_max", RF_REAL, RF_OUTPUT, "deg", -INFINITY, INFINITY, 1},
    {"beta_min", RF_REAL, RF_OUTPUT, "deg", -INFINITY, INFINITY, 1},
    {"a0", RF_REAL, RF_OUTPUT, "deg", -INFINITY, INFINITY, 1},
    {"a1", RF_REAL, RF_OUTPUT, "deg", -INFINITY, INFINITY, 1},
    {"b1", RF_REAL, RF_OUTPUT, "deg", -INFINITY, INFINITY, 1},
    {"hub_Fx", RF_REAL, RF_OUTPUT, "lbf", -INFINITY, INFINITY, 1},
    {"hub_Fy", RF_REAL, RF_OUTPUT, "lbf", -INFINITY, INFINITY, 1},
    {"hub_Fz", RF_REAL, RF_OUTPUT, "lbf", -INFINITY, INFINITY, 1},
    {"hub_Mx", RF_REAL, RF_OUTPUT, "lbf.ft", -INFINITY, INFINITY, 1},
    {"hub_My", RF_REAL, RF_OUTPUT, "lbf.ft", -INFINITY, INFINITY, 1},
    {"hub_Mz", RF_REAL, RF_OUTPUT, "lbf.ft", -INFINITY, INFINITY, 1},
    {"steady", RF_BOOLEAN, RF_OUTPUT, "", -INFINITY, INFINITY, 1},
    {"diverged", RF_BOOLEAN, RF_OUTPUT, "", -INFINITY, INFINITY, 1},
    {"verdict", RF_INTEGER, RF_OUTPUT, "", -INFINITY, INFINITY, 1},
    {"mach_clamped", RF_INTEGER, RF_OUTPUT, "", -INFINITY, INFINITY, 1},
    {"thrust_step", RF_REAL, RF_OUTPUT, "lbf", -INFINITY, INFINITY, 1},
    {"hub_Fx_step", RF_REAL, RF_OUTPUT, "lbf", -INFINITY, INFINITY, 1},
    {"hub_Fy_step", RF_REAL, RF_OUTPUT, "lbf", -INFINITY, INFINITY, 1},
    {"hub_Fz_step", RF_REAL, RF_OUTPUT, "lbf", -INFINITY, INFINITY, 1},
    {"hub_Mx_step", RF_REAL, RF_OUTPUT, "lbf.ft", -INFINITY, INFINITY, 1},
    {"hub_My_step", RF_REAL, RF_OUTPUT, "lbf.ft", -INFINITY, INFINITY, 1},
    {"hub_Mz_step", RF_REAL, RF_OUTPUT, "lbf.ft", -INFINITY, INFINITY, 1},
};

/* unit conversions (rotor_fmu/units.py) */
#define RF_DEG 0.017453292519943295
#define RF_RPM 0.10471975511965977
#define RF_HP_FTLBFS 550.0
#define RF_G_FTS2 32.174

#endif
