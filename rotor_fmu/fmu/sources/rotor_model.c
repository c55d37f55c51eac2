/* The AutorotatingRotorNative model (see rotor_model.h): parameters -> the TSM kernel's set-up
 * (Simulation._build_rotor), communication steps (AutorotatingRotor.do_step in rotor_fmu/fmu/slave.py)
 * and the outputs (Simulation.step_values and revolution_values: sec. 2.2.1, 2.2.2). */
#include "rotor_model.h"

#include "c81_section.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PARAMETER_FILE "parameters.txt"
#define STATE_MAGIC 0x31534652u /* "RFS1" */
#define MAX_BLADES 1000
#define MAX_ELEMENTS 100000

static const double TWO_PI = 6.283185307179586; /* 2 math.pi */

static const char *const INFLOW_MODELS[] = {"none", "uniform", "pitt-peters", "pitt-peters-dynamic"};
static const int INFLOW_CODES[] = {TSM_INFLOW_NONE, TSM_INFLOW_UNIFORM, TSM_INFLOW_PITT_PETERS,
                                   TSM_INFLOW_PITT_PETERS_DYNAMIC};
static const char *const FLAP_CHECKS[] = {"settled", "amplitude", "always"};
static const int FLAP_CHECK_CODES[] = {TSM_FLAP_CHECK_SETTLED, TSM_FLAP_CHECK_AMPLITUDE, TSM_FLAP_CHECK_ALWAYS};

/* ---------------------------------------------------------------- messages */
static void logf_(const rf_model *m, int status, const char *fmt, ...) {
    char buf[RF_MESSAGE_SIZE];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (m->log) m->log(m->log_ctx, status, buf);
}

/* a number as Python's format(x, "g") ("nan", "inf", "-inf" when not finite) */
static const char *fmt_g(double x, char *buf, size_t n) {
    if (isnan(x)) snprintf(buf, n, "nan");
    else if (isinf(x)) snprintf(buf, n, x > 0 ? "inf" : "-inf");
    else snprintf(buf, n, "%g", x);
    return buf;
}

static int find_vr(const char *name) {
    for (int i = 0; i < RF_N_VARIABLES; i++)
        if (strcmp(RF_VARIABLES[i].name, name) == 0) return i;
    return -1;
}

static char *dup_string(const char *s) {
    size_t n = strlen(s) + 1;
    char *out = malloc(n);
    if (out) memcpy(out, s, n);
    return out;
}

/* ---------------------------------------------------------------- start values */
static int trim_line(char *line) {
    size_t n = strlen(line);
    while (n > 0 && (line[n - 1] == '\n' || line[n - 1] == '\r')) line[--n] = '\0';
    return (int)n;
}

static int read_profile(rf_model *m, const char *name, char *rest, char *error) {
    int *count;
    double *xs, *vs;
    if (strcmp(name, "rotor.chord_ft") == 0) {
        count = &m->chord_nodes, xs = m->chord_x, vs = m->chord_v;
    } else if (strcmp(name, "rotor.twist_deg") == 0) {
        count = &m->twist_nodes, xs = m->twist_x, vs = m->twist_v;
    } else {
        snprintf(error, RF_MESSAGE_SIZE, "%.240s: no table allowed for %.240s", PARAMETER_FILE, name);
        return -1;
    }
    int n = 0;
    char *p = rest, *end;
    for (;;) {
        double xv = strtod(p, &end);
        if (end == p) break;
        p = end;
        double vv = strtod(p, &end);
        if (end == p || n >= RF_PROFILE_MAX) {
            snprintf(error, RF_MESSAGE_SIZE, "%.240s: bad table for %.240s", PARAMETER_FILE, name);
            return -1;
        }
        p = end;
        xs[n] = xv, vs[n] = vv, n++;
    }
    if (n < 2) {
        snprintf(error, RF_MESSAGE_SIZE, "%.240s: the table of %.240s needs two rows", PARAMETER_FILE, name);
        return -1;
    }
    *count = n;
    return 0;
}

/* resources/parameters.txt: one "name value" line per input and parameter (the build rotor's
 * values), and "name@table x0 v0 x1 v1 ..." for a chord or twist table. */
static int read_start_values(rf_model *m, char *error) {
    char path[4096];
    if (!m->resources) {
        snprintf(error, RF_MESSAGE_SIZE, "no resources folder (fmuResourceLocation): %.240s is needed",
                 PARAMETER_FILE);
        return -1;
    }
    snprintf(path, sizeof path, "%.240s/%.240s", m->resources, PARAMETER_FILE);
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(error, RF_MESSAGE_SIZE, "cannot read %.240s: %.240s", path, strerror(errno));
        return -1;
    }
    char line[8192];
    int status = 0, seen = 0;
    m->chord_nodes = m->twist_nodes = 0;
    while (status == 0 && fgets(line, sizeof line, f)) {
        trim_line(line);
        if (line[0] == '\0' || line[0] == '#') continue;
        char *sp = strchr(line, ' ');
        char *value = sp ? sp + 1 : line + strlen(line);
        if (sp) *sp = '\0';
        char *at = strchr(line, '@');
        if (at) {
            *at = '\0';
            status = read_profile(m, line, value, error);
            continue;
        }
        int vr = find_vr(line);
        if (vr < 0 || RF_VARIABLES[vr].causality == RF_OUTPUT) {
            snprintf(error, RF_MESSAGE_SIZE, "%.240s: unknown variable %.240s", path, line);
            status = -1;
            break;
        }
        char *end;
        switch (RF_VARIABLES[vr].type) {
        case RF_REAL:
            m->d.real[vr] = strtod(value, &end);
            if (end == value) status = -1;
            break;
        case RF_INTEGER:
            m->d.integer[vr] = (int)strtol(value, &end, 10);
            if (end == value) status = -1;
            break;
        case RF_BOOLEAN:
            m->d.integer[vr] = strcmp(value, "true") == 0;
            break;
        case RF_STRING:
            free(m->string[vr]);
            m->string[vr] = dup_string(value);
            if (!m->string[vr]) status = -1;
            break;
        }
        if (status) snprintf(error, RF_MESSAGE_SIZE, "%.240s: bad value %.240s for %.240s", path, value, line);
        seen++;
    }
    fclose(f);
    return status;
}

/* ---------------------------------------------------------------- life cycle */
rf_model *rf_new(const char *resources, rf_log_fn log, void *log_ctx, char *error) {
    rf_model *m = calloc(1, sizeof *m);
    if (!m) {
        snprintf(error, RF_MESSAGE_SIZE, "out of memory");
        return NULL;
    }
    m->log = log, m->log_ctx = log_ctx;
    if (resources) m->resources = dup_string(resources);
    for (int i = 0; i < RF_N_VARIABLES; i++)
        if (RF_VARIABLES[i].type == RF_STRING) m->string[i] = dup_string("");
    if (rf_reset(m) != RF_OK) {
        snprintf(error, RF_MESSAGE_SIZE, "%.240s", m->config_error);
        rf_free(m);
        return NULL;
    }
    return m;
}

static void free_engine(rf_model *m) {
    free(m->beta), free(m->beta_dot), free(m->ck_beta), free(m->ck_beta_dot);
    free(m->x), free(m->chord), free(m->twist), free(m->w_lift), free(m->w_drag);
    free(m->sect_alpha), free(m->sect_mach), free(m->sect_cl), free(m->sect_cd);
    m->beta = m->beta_dot = m->ck_beta = m->ck_beta_dot = NULL;
    m->x = m->chord = m->twist = m->w_lift = m->w_drag = NULL;
    m->sect_alpha = m->sect_mach = m->sect_cl = m->sect_cd = NULL;
    for (int i = 0; i < RF_N_VARIABLES; i++) free(m->built_string[i]), m->built_string[i] = NULL;
    m->d.engine = 0;
}

void rf_free(rf_model *m) {
    if (!m) return;
    free_engine(m);
    for (int i = 0; i < RF_N_VARIABLES; i++) free(m->string[i]);
    free(m->resources);
    free(m);
}

static void initial_outputs(rf_model *m) {
    for (int i = 0; i < RF_N_VARIABLES; i++)
        if (RF_VARIABLES[i].causality == RF_OUTPUT) m->d.real[i] = 0.0, m->d.integer[i] = 0;
    double rpm0 = m->d.real[RF_VR_criteria_initial_rpm];
    m->d.real[RF_VR_rpm] = rpm0;
    m->d.real[RF_VR_Omega] = rpm0 * RF_RPM;
}

int rf_reset(rf_model *m) {
    free_engine(m);
    memset(&m->d, 0, sizeof m->d);
    /* the defaults of DEFAULT_INPUTS; parameters.txt gives them all again */
    m->d.real[RF_VR_alpha_s] = 10.0;
    m->d.real[RF_VR_V] = 200.0;
    if (read_start_values(m, m->config_error) != 0) return RF_ERROR;
    m->config_error[0] = '\0';
    for (int i = 0; i < RF_N_INPUTS; i++) m->d.applied[i] = NAN;
    m->d.reported = RF_VERDICT_RUNNING;
    initial_outputs(m);
    return RF_OK;
}

/* ---------------------------------------------------------------- variables */
static int check_vr(const rf_model *m, unsigned vr, rf_type type, const char *what) {
    if (vr >= RF_N_VARIABLES) {
        logf_(m, RF_ERROR, "%.240s: no variable with value reference %u", what, vr);
        return RF_ERROR;
    }
    if (RF_VARIABLES[vr].type != type) {
        logf_(m, RF_ERROR, "%.240s: variable %.240s (value reference %u) is not of that type", what,
              RF_VARIABLES[vr].name, vr);
        return RF_ERROR;
    }
    return RF_OK;
}

static int check_settable(const rf_model *m, unsigned vr) {
    if (RF_VARIABLES[vr].causality == RF_OUTPUT) {
        logf_(m, RF_ERROR, "variable %.240s is an output: it cannot be set", RF_VARIABLES[vr].name);
        return RF_ERROR;
    }
    if (RF_VARIABLES[vr].causality == RF_PARAMETER && m->d.engine)
        logf_(m, RF_WARNING, "parameter %.240s set after initialization: it takes effect after a reset",
              RF_VARIABLES[vr].name);
    return RF_OK;
}

int rf_set_real(rf_model *m, unsigned vr, double value) {
    if (check_vr(m, vr, RF_REAL, "fmi2SetReal") || check_settable(m, vr)) return RF_ERROR;
    m->d.real[vr] = value; /* inputs are checked when a step uses them */
    return RF_OK;
}

int rf_set_integer(rf_model *m, unsigned vr, int value, int boolean) {
    const char *what = boolean ? "fmi2SetBoolean" : "fmi2SetInteger";
    if (check_vr(m, vr, boolean ? RF_BOOLEAN : RF_INTEGER, what) || check_settable(m, vr)) return RF_ERROR;
    m->d.integer[vr] = boolean ? value != 0 : value;
    return RF_OK;
}

int rf_set_string(rf_model *m, unsigned vr, const char *value) {
    if (check_vr(m, vr, RF_STRING, "fmi2SetString") || check_settable(m, vr)) return RF_ERROR;
    char *copy = dup_string(value ? value : "");
    if (!copy) {
        logf_(m, RF_ERROR, "fmi2SetString %.240s: out of memory", RF_VARIABLES[vr].name);
        return RF_ERROR;
    }
    free(m->string[vr]);
    m->string[vr] = copy;
    return RF_OK;
}

int rf_get_real(const rf_model *m, unsigned vr, double *value) {
    if (check_vr(m, vr, RF_REAL, "fmi2GetReal")) return RF_ERROR;
    *value = m->d.real[vr];
    return RF_OK;
}

int rf_get_integer(const rf_model *m, unsigned vr, int *value, int boolean) {
    if (check_vr(m, vr, boolean ? RF_BOOLEAN : RF_INTEGER, boolean ? "fmi2GetBoolean" : "fmi2GetInteger"))
        return RF_ERROR;
    *value = m->d.integer[vr];
    return RF_OK;
}

int rf_get_string(const rf_model *m, unsigned vr, const char **value) {
    if (check_vr(m, vr, RF_STRING, "fmi2GetString")) return RF_ERROR;
    *value = m->string[vr];
    return RF_OK;
}

void rf_setup_experiment(rf_model *m, double start_time) {
    m->d.t0 = start_time;
    m->d.started = 1;
}

/* ---------------------------------------------------------------- the section */
/* The C81 table (c81_section.c: the arrays the Python engine hands the kernel, bit for bit). */
static int load_table(rf_model *m, const char *path, const char *table) {
    rf_c81 t;
    char error[RF_MESSAGE_SIZE];
    if (rf_c81_section(path, &t, error, sizeof error) != 0) {
        snprintf(m->config_error, RF_MESSAGE_SIZE, "parameter airfoil.table = '%.200s': %.700s", table, error);
        return -1;
    }
    m->sect_alpha = t.alpha_rad, m->sect_mach = t.mach, m->sect_cl = t.cl, m->sect_cd = t.cd;
    tsm_section *s = &m->section;
    s->kind = t.kind, s->lift_slope_per_rad = 0.0, s->drag0 = 0.0;
    s->n_alpha = t.n_alpha, s->n_mach = t.n_mach;
    s->alpha_rad = t.alpha_rad, s->mach = t.mach, s->cl = t.cl, s->cd = t.cd;
    m->mach_max = t.mach[t.n_mach - 1];
    return 0;
}

static int build_section(rf_model *m) {
    const char *table = m->string[RF_VR_airfoil_table];
    m->mach_max = INFINITY;
    if (!table || !table[0]) {
        tsm_section *s = &m->section;
        memset(s, 0, sizeof *s);
        s->kind = TSM_LINEAR;
        s->lift_slope_per_rad = m->d.real[RF_VR_airfoil_lift_slope_per_rad];
        s->drag0 = m->d.real[RF_VR_airfoil_drag];
        return 0;
    }
    char path[8192];
    int absolute = table[0] == '/' || table[0] == '\\' || (table[0] && table[1] == ':'); /* C:\\ */
    if (absolute || !m->resources) /* absolute, or relative to the resources folder */
        snprintf(path, sizeof path, "%s", table);
    else
        snprintf(path, sizeof path, "%s/%s", m->resources, table);
    return load_table(m, path, table);
}

/* ---------------------------------------------------------------- parameters -> engine */
#define REAL(name) (m->d.real[RF_VR_##name])
#define FAIL(...) (snprintf(m->config_error, RF_MESSAGE_SIZE, __VA_ARGS__), -1)

static int code_of(const char *value, const char *const *names, const int *codes, int n) {
    for (int i = 0; i < n; i++)
        if (strcmp(value, names[i]) == 0) return codes[i];
    return -1;
}

/* the checks of rotor_fmu.rotor (config_from_dict, validate), in the FMU's names */
static int check_parameters(rf_model *m) {
    char a[32], b[32];
    for (int i = 0; i < RF_N_VARIABLES; i++) {
        if (RF_VARIABLES[i].causality != RF_PARAMETER || RF_VARIABLES[i].type != RF_REAL) continue;
        double v = m->d.real[i];
        if (!isfinite(v))
            return FAIL("parameter %.240s = %.240s: expected a finite number", RF_VARIABLES[i].name, fmt_g(v, a, 32));
        if (v < 0.0 && i != RF_VR_rotor_twist_deg)
            return FAIL("%.240s = %.240s: expected a number >= 0", RF_VARIABLES[i].name, fmt_g(v, a, 32));
    }
    if (!(REAL(rotor_radius_ft) > 0))
        return FAIL("rotor.radius_ft = %.240s: expected a number > 0", fmt_g(REAL(rotor_radius_ft), a, 32));
    if (m->chord_nodes == 0 && !(REAL(rotor_chord_ft) > 0))
        return FAIL("rotor.chord_ft = %.240s: expected a number > 0", fmt_g(REAL(rotor_chord_ft), a, 32));
    if (!(REAL(rotor_flap_inertia_slugft2) > 0))
        return FAIL("rotor.flap_inertia_slugft2 = %.240s: expected a number > 0",
                    fmt_g(REAL(rotor_flap_inertia_slugft2), a, 32));
    if (!(REAL(rotor_polar_inertia_slugft2) > 0))
        return FAIL("rotor.polar_inertia_slugft2 = %.240s: expected a number > 0",
                    fmt_g(REAL(rotor_polar_inertia_slugft2), a, 32));
    if (!(REAL(rotor_hinge_offset_ft) < REAL(rotor_radius_ft)))
        return FAIL("rotor.hinge_offset_ft = %.240s: allowed 0 <= e < radius_ft", fmt_g(REAL(rotor_hinge_offset_ft), a, 32));
    if (!(REAL(rotor_hinge_offset_ft) <= REAL(rotor_cutout_ft) && REAL(rotor_cutout_ft) < REAL(rotor_radius_ft)))
        return FAIL("rotor.cutout_ft = %.240s: allowed hinge_offset_ft <= cutout < radius_ft",
                    fmt_g(REAL(rotor_cutout_ft), a, 32));
    if (!(REAL(rotor_cutout_ft) / REAL(rotor_radius_ft) < REAL(rotor_tip_loss) && REAL(rotor_tip_loss) <= 1.0))
        return FAIL("rotor.tip_loss = %.240s: allowed cutout/radius < B <= 1", fmt_g(REAL(rotor_tip_loss), a, 32));
    if (!(REAL(airfoil_lift_slope_per_rad) > 0) && !m->string[RF_VR_airfoil_table][0])
        return FAIL("airfoil.lift_slope_per_rad = %.240s: expected a number > 0",
                    fmt_g(REAL(airfoil_lift_slope_per_rad), a, 32));
    static const int positive[] = {RF_VR_criteria_flap_limit_deg, RF_VR_criteria_steady_rpm_band,
                                   RF_VR_criteria_steady_window_s, RF_VR_criteria_t_max_s,
                                   RF_VR_criteria_initial_rpm, RF_VR_criteria_dt_s};
    for (size_t k = 0; k < sizeof positive / sizeof positive[0]; k++)
        if (!(m->d.real[positive[k]] > 0))
            return FAIL("%.240s = %.240s: expected a number > 0", RF_VARIABLES[positive[k]].name,
                        fmt_g(m->d.real[positive[k]], a, 32));
    if (!(REAL(criteria_flap_hard_limit_deg) >= REAL(criteria_flap_limit_deg)))
        return FAIL("criteria.flap_hard_limit_deg = %.240s: must be >= criteria.flap_limit_deg (%.240s)",
                    fmt_g(REAL(criteria_flap_hard_limit_deg), a, 32), fmt_g(REAL(criteria_flap_limit_deg), b, 32));
    if (REAL(criteria_dt_s) > 0.01)
        return FAIL("criteria.dt_s = %.240s: allowed 0 < dt_s <= 0.01 s", fmt_g(REAL(criteria_dt_s), a, 32));
    if (!(REAL(criteria_min_rpm) < REAL(criteria_initial_rpm) && REAL(criteria_initial_rpm) < REAL(criteria_max_rpm)))
        return FAIL("criteria.initial_rpm = %.240s: must lie between criteria.min_rpm (%.240s) and criteria.max_rpm",
                    fmt_g(REAL(criteria_initial_rpm), a, 32), fmt_g(REAL(criteria_min_rpm), b, 32));
    int blades = m->d.integer[RF_VR_rotor_blades], elements = m->d.integer[RF_VR_numerics_elements];
    if (blades < 1 || blades > MAX_BLADES)
        return FAIL("rotor.blades = %d: allowed 1 .. %d", blades, MAX_BLADES);
    if (elements < 2 || elements > MAX_ELEMENTS)
        return FAIL("numerics.elements = %d: allowed 2 .. %d", elements, MAX_ELEMENTS);
    const char *model = m->string[RF_VR_inflow_model];
    if (code_of(model, INFLOW_MODELS, INFLOW_CODES, 4) < 0)
        return FAIL("inflow.model = '%.240s': allowed: pitt-peters, pitt-peters-dynamic, uniform, none", model);
    const char *check = m->string[RF_VR_criteria_flap_check];
    if (code_of(check, FLAP_CHECKS, FLAP_CHECK_CODES, 3) < 0)
        return FAIL("criteria.flap_check = '%.240s': allowed: settled, amplitude, always", check);
    return 0;
}

static int build_engine(rf_model *m) {
    if (check_parameters(m) != 0 || build_section(m) != 0) return -1;
    int b = m->d.integer[RF_VR_rotor_blades], n = m->d.integer[RF_VR_numerics_elements];
    m->blades = b, m->elements = n;
    size_t bs = sizeof(double) * (size_t)b, ns = sizeof(double) * (size_t)n;
    m->beta = malloc(bs), m->beta_dot = malloc(bs), m->ck_beta = malloc(bs), m->ck_beta_dot = malloc(bs);
    m->x = malloc(ns), m->chord = malloc(ns), m->twist = malloc(ns), m->w_lift = malloc(ns);
    m->w_drag = malloc(ns);
    if (!(m->beta && m->beta_dot && m->ck_beta && m->ck_beta_dot && m->x && m->chord && m->twist &&
          m->w_lift && m->w_drag))
        return FAIL("out of memory for %d blades and %d elements", b, n);
    double radius = REAL(rotor_radius_ft);
    /* the blade elements (Simulation._build_rotor) */
    tsm_elements(n, REAL(rotor_cutout_ft) / radius, REAL(rotor_tip_loss), m->x, m->w_lift, m->w_drag);
    tsm_profile(n, m->x, m->chord_nodes, m->chord_x, m->chord_v, REAL(rotor_chord_ft), 0.0, 1.0, m->chord);
    tsm_profile(n, m->x, m->twist_nodes, m->twist_x, m->twist_v, 0.0, REAL(rotor_twist_deg), RF_DEG,
                m->twist);
    m->rotor.blades = b, m->rotor.elements = n;
    m->rotor.x = m->x, m->rotor.chord_ft = m->chord, m->rotor.twist_rad = m->twist;
    m->rotor.w_lift = m->w_lift, m->rotor.w_drag = m->w_drag;
    tsm_rotor_config c;
    memset(&c, 0, sizeof c);
    c.radius_ft = radius;
    c.cutout_ft = REAL(rotor_cutout_ft);
    c.tip_loss = REAL(rotor_tip_loss);
    c.hinge_offset_ft = REAL(rotor_hinge_offset_ft);
    c.flap_inertia_slugft2 = REAL(rotor_flap_inertia_slugft2);
    c.blade_weight_moment_lbft = REAL(rotor_blade_weight_moment_lbft);
    c.polar_inertia_slugft2 = REAL(rotor_polar_inertia_slugft2);
    c.g_fts2 = RF_G_FTS2;
    c.dt_s = REAL(criteria_dt_s);
    c.inflow_model = code_of(m->string[RF_VR_inflow_model], INFLOW_MODELS, INFLOW_CODES, 4);
    c.relaxation_time_s = REAL(inflow_relaxation_time_s);
    c.flap_limit_deg = REAL(criteria_flap_limit_deg);
    c.flap_hard_limit_deg = REAL(criteria_flap_hard_limit_deg);
    c.steady_rpm_band = REAL(criteria_steady_rpm_band);
    c.steady_window_s = REAL(criteria_steady_window_s);
    c.t_max_s = REAL(criteria_t_max_s);
    c.min_rpm = REAL(criteria_min_rpm);
    c.max_rpm = REAL(criteria_max_rpm);
    c.flap_check = code_of(m->string[RF_VR_criteria_flap_check], FLAP_CHECKS, FLAP_CHECK_CODES, 3);
    c.continuous = !m->d.integer[RF_VR_stop_at_verdict];
    c.hub_motion = m->d.integer[RF_VR_hub_motion] != 0; /* the moving-hub flapping (p_hub, q_hub act) */
    tsm_params(&c, m->p);
    m->check_mach = isfinite(m->mach_max) && !m->d.integer[RF_VR_clamp_mach];
    /* the parameters it was built with */
    memcpy(m->built_real, m->d.real, sizeof m->built_real);
    memcpy(m->built_integer, m->d.integer, sizeof m->built_integer);
    for (int i = 0; i < RF_N_VARIABLES; i++)
        if (m->string[i] && !(m->built_string[i] = dup_string(m->string[i]))) return FAIL("out of memory");
    m->d.engine = 1;
    return 0;
}

static int parameters_changed(const rf_model *m) {
    for (int i = 0; i < RF_N_VARIABLES; i++) {
        if (RF_VARIABLES[i].causality != RF_PARAMETER) continue;
        switch (RF_VARIABLES[i].type) {
        case RF_REAL:
            if (memcmp(&m->d.real[i], &m->built_real[i], sizeof(double)) != 0) return 1;
            break;
        case RF_STRING:
            if (strcmp(m->string[i], m->built_string[i]) != 0) return 1;
            break;
        default:
            if (m->d.integer[i] != m->built_integer[i]) return 1;
        }
    }
    return 0;
}

/* ---------------------------------------------------------------- outputs */
static const char *verdict_name(int code) {
    static const char *const names[] = {"running", "steady", "flap divergence", "rotor stall", "overspeed",
                                        "timeout"};
    return code >= 0 && code <= 5 ? names[code] : "unknown";
}

static int is_failure(int code) {
    return code == RF_VERDICT_FLAP_DIVERGENCE || code == RF_VERDICT_ROTOR_STALL || code == RF_VERDICT_OVERSPEED;
}

static void put(rf_model *m, int vr, double value) {
    if (isfinite(value)) m->d.real[vr] = value; /* a value that is not finite keeps the last finite one */
}

/* Simulation.step_values and revolution_values (sec. 2.2.2), the verdict outputs */
static void update_outputs(rf_model *m) {
    const double *s = m->d.s;
    double omega = s[TSM_S_OMEGA];
    double psi = fmod(s[TSM_S_PSI], TWO_PI); /* Python's %: psi >= 0 */
    if (psi < 0) psi += TWO_PI;
    put(m, RF_VR_Omega, omega);
    put(m, RF_VR_rpm, omega / RF_RPM);
    put(m, RF_VR_azimuth, psi / RF_DEG);
    put(m, RF_VR_thrust, s[TSM_S_THRUST]);
    put(m, RF_VR_torque, s[TSM_S_TORQUE]);
    put(m, RF_VR_mu, s[TSM_S_MU]);
    put(m, RF_VR_lambda, s[TSM_S_LAMBDA]);
    put(m, RF_VR_CT, s[TSM_S_CT]);
    put(m, RF_VR_beta_1, m->beta[0] / RF_DEG);
    put(m, RF_VR_hub_Fx, s[TSM_S_FX]);
    put(m, RF_VR_hub_Fy, s[TSM_S_FY]);
    put(m, RF_VR_hub_Fz, s[TSM_S_FZ]);
    put(m, RF_VR_hub_Mx, s[TSM_S_MX]);
    put(m, RF_VR_hub_My, s[TSM_S_MY]);
    put(m, RF_VR_hub_Mz, 0.0); /* a free-wheeling rotor passes no shaft torque to the airframe */
    double t_ave = s[TSM_L_THRUST], b_max = s[TSM_L_BMAX], b_min = s[TSM_L_BMIN];
    double alpha_s = m->d.applied[RF_VR_alpha_s], v = m->d.applied[RF_VR_V];
    double alpha_t = alpha_s * RF_DEG + 0.5 * (b_max - b_min); /* sec. 2.2.2: tilted back by half the range */
    double lift = t_ave * cos(alpha_t), drag = t_ave * sin(alpha_t);
    put(m, RF_VR_thrust_avg, t_ave);
    put(m, RF_VR_lift, lift);
    put(m, RF_VR_drag, drag);
    put(m, RF_VR_lift_to_drag, drag != 0 ? lift / drag : INFINITY);
    put(m, RF_VR_torque_avg, s[TSM_L_TORQUE]);
    put(m, RF_VR_power, drag * v / RF_HP_FTLBFS);
    put(m, RF_VR_beta_max, b_max / RF_DEG);
    put(m, RF_VR_beta_min, b_min / RF_DEG);
    put(m, RF_VR_a0, s[TSM_L_A0] / RF_DEG);
    put(m, RF_VR_a1, s[TSM_L_A1] / RF_DEG);
    put(m, RF_VR_b1, s[TSM_L_B1] / RF_DEG);
    /* thrust and hub loads averaged over the engine steps of the last doStep (Simulation.step_means;
     * the instantaneous values when it took none) */
    double n_step = s[TSM_C_N];
    put(m, RF_VR_thrust_step, n_step > 0 ? s[TSM_C_THRUST] / n_step : s[TSM_S_THRUST]);
    put(m, RF_VR_hub_Fx_step, n_step > 0 ? s[TSM_C_FX] / n_step : s[TSM_S_FX]);
    put(m, RF_VR_hub_Fy_step, n_step > 0 ? s[TSM_C_FY] / n_step : s[TSM_S_FY]);
    put(m, RF_VR_hub_Fz_step, n_step > 0 ? s[TSM_C_FZ] / n_step : s[TSM_S_FZ]);
    put(m, RF_VR_hub_Mx_step, n_step > 0 ? s[TSM_C_MX] / n_step : s[TSM_S_MX]);
    put(m, RF_VR_hub_My_step, n_step > 0 ? s[TSM_C_MY] / n_step : s[TSM_S_MY]);
    put(m, RF_VR_hub_Mz_step, 0.0);
    int status = (int)s[TSM_S_STATUS];
    m->d.integer[RF_VR_steady] = status == RF_VERDICT_STEADY;
    m->d.integer[RF_VR_diverged] = is_failure(status);
    m->d.integer[RF_VR_verdict] = status;
    m->d.integer[RF_VR_mach_clamped] = (int)s[TSM_S_N_CLAMPED];
    if (status != m->d.reported) {
        if (is_failure(status))
            logf_(m, RF_WARNING, "%.240s at t = %.3f s (rpm %.1f, beta_1 %.2f deg): the rotor is frozen, diverged = true",
                  verdict_name(status), m->d.t0 + s[TSM_S_T], m->d.real[RF_VR_rpm], m->d.real[RF_VR_beta_1]);
        m->d.reported = status;
    }
}

/* ---------------------------------------------------------------- initialization and steps */
int rf_initialize(rf_model *m) {
    if (m->d.engine) return RF_OK;
    m->config_error[0] = '\0';
    if (build_engine(m) != 0) {
        free_engine(m);
        logf_(m, RF_ERROR, "%s", m->config_error);
        return RF_ERROR;
    }
    tsm_reset(REAL(criteria_initial_rpm), m->blades, m->d.s, m->beta, m->beta_dot, m->d.ring);
    for (int i = 0; i < RF_N_INPUTS; i++) m->d.applied[i] = NAN;
    m->d.reported = RF_VERDICT_RUNNING;
    update_outputs(m);
    return RF_OK;
}

/* the inputs' check (rotor_fmu.limits via fmu_variables.h): NULL, or the message in buf */
static const char *input_problem(const rf_model *m, char *buf, size_t n) {
    char a[32], lo[32], hi[32];
    for (int i = 0; i < RF_N_INPUTS; i++) {
        const rf_variable *v = &RF_VARIABLES[i];
        double x = m->d.real[i];
        if (!isfinite(x)) {
            snprintf(buf, n, "input %.40s = %s %.20s: expected a finite number", v->name, fmt_g(x, a, 32), v->unit);
            return buf;
        }
        if (x > v->high || x < v->low || (x == v->low && !v->low_inclusive)) {
            fmt_g(x, a, 32), fmt_g(v->low, lo, 32), fmt_g(v->high, hi, 32);
            if (isfinite(v->high))
                snprintf(buf, n, "input %.40s = %s %.20s: allowed %s .. %s %.20s", v->name, a, v->unit, lo, hi,
                         v->unit);
            else
                snprintf(buf, n, "input %.40s = %s %.20s: allowed %.40s %s %s %.20s", v->name, a, v->unit, v->name,
                         v->low_inclusive ? ">=" : ">", lo, v->unit);
            return buf;
        }
    }
    return NULL;
}

static int frozen(const rf_model *m) {
    return m->d.integer[RF_VR_diverged] ||
           (m->built_integer[RF_VR_stop_at_verdict] && m->d.integer[RF_VR_verdict] != RF_VERDICT_RUNNING);
}

int rf_do_step(rf_model *m, double t, double h) {
    char buf[RF_MESSAGE_SIZE], a[32], b[32];
    if (!m->d.engine) {
        if (m->config_error[0] == '\0') rf_initialize(m);
        if (!m->d.engine) {
            logf_(m, RF_DISCARD, "no step: %.1000s", m->config_error);
            return RF_DISCARD;
        }
    }
    if (!(isfinite(t) && isfinite(h) && h >= 0.0)) {
        logf_(m, RF_DISCARD,
              "do_step(currentCommunicationPoint = %.240s, communicationStepSize = %.240s): expected finite values "
              "and a step size >= 0",
              fmt_g(t, a, 32), fmt_g(h, b, 32));
        return RF_DISCARD;
    }
    if (!m->d.started) m->d.t0 = t, m->d.started = 1;
    const char *problem = input_problem(m, buf, sizeof buf);
    if (problem) {
        logf_(m, RF_DISCARD, "step at t = %.240s s discarded: %.240s", fmt_g(t, a, 32), problem);
        return RF_DISCARD;
    }
    const int hub_motion = m->built_integer[RF_VR_hub_motion] != 0;
    if (!hub_motion && (m->d.real[RF_VR_p_hub] != 0.0 || m->d.real[RF_VR_q_hub] != 0.0)) {
        char c[32];
        logf_(m, RF_DISCARD,
              "step at t = %.240s s discarded: p_hub, q_hub = %.240s, %.240s rad/s need the parameter hub_motion = "
              "true (the seed's eq. 1 has no shaft rates)",
              fmt_g(t, a, 32), fmt_g(m->d.real[RF_VR_p_hub], b, 32), fmt_g(m->d.real[RF_VR_q_hub], c, 32));
        return RF_DISCARD;
    }
    if (memcmp(m->d.applied, m->d.real, sizeof m->d.applied) != 0) {
        /* acts from the next engine step (seed sec. 2.2.1 marching) */
        const double *x = m->d.real;
        tsm_inputs(x[RF_VR_theta0], x[RF_VR_A1], x[RF_VR_B1], x[RF_VR_alpha_s], x[RF_VR_V], x[RF_VR_rho],
                   x[RF_VR_speed_of_sound], m->d.u);
        if (hub_motion) { /* the hub rates (Simulation.set_hub_rates) */
            m->d.u[TSM_U_P_HUB] = x[RF_VR_p_hub];
            m->d.u[TSM_U_Q_HUB] = x[RF_VR_q_hub];
        }
        memcpy(m->d.applied, m->d.real, sizeof m->d.applied);
    }
    double *s = m->d.s;
    int status = RF_OK;
    if (fabs(t - m->d.t0 - s[TSM_S_T]) > 0.5 * m->p[TSM_P_DT] && !frozen(m)) {
        char c[32];
        logf_(m, RF_WARNING, "do_step at t = %.240s s but the engine is at t = %.240s s: it marches on to t + h = %.240s s",
              fmt_g(t, a, 32), fmt_g(m->d.t0 + s[TSM_S_T], b, 32), fmt_g(t + h, c, 32));
        status = RF_WARNING;
    }
    size_t bs = sizeof(double) * (size_t)m->blades;
    double clamped_before = s[TSM_S_N_CLAMPED];
    if (m->check_mach) {
        memcpy(m->ck_s, s, sizeof m->ck_s);
        memcpy(m->ck_ring, m->d.ring, sizeof m->ck_ring);
        memcpy(m->ck_beta, m->beta, bs);
        memcpy(m->ck_beta_dot, m->beta_dot, bs);
    }
    /* a new communication step: its averages start afresh (Simulation.advance) */
    for (int k = TSM_C_N; k <= TSM_C_MY; k++) s[k] = 0.0;
    double t_stop = t + h - m->d.t0;
    if (tsm_march(m->p, 1, m->d.u, s, m->beta, m->beta_dot, m->d.ring, &t_stop, &m->rotor, &m->section, 0) != 0) {
        logf_(m, RF_ERROR, "step at t = %.240s s: the kernel could not allocate its scratch", fmt_g(t, a, 32));
        return RF_ERROR;
    }
    if (m->check_mach && s[TSM_S_N_CLAMPED] > clamped_before) {
        memcpy(s, m->ck_s, sizeof m->ck_s);
        memcpy(m->d.ring, m->ck_ring, sizeof m->ck_ring);
        memcpy(m->beta, m->ck_beta, bs);
        memcpy(m->beta_dot, m->ck_beta_dot, bs);
        double r = m->p[TSM_P_R], omega = s[TSM_S_OMEGA], v = m->d.applied[RF_VR_V];
        double sound = m->d.applied[RF_VR_speed_of_sound];
        double tip = (omega * r + v * cos(m->d.applied[RF_VR_alpha_s] * RF_DEG)) / sound;
        char c[32], d[32];
        logf_(m, RF_DISCARD,
              "step at t = %.240s s discarded: Mach number beyond the airfoil table (its last Mach is %.240s; advancing "
              "tip about %.3f with V = %.240s ft/s, rpm = %.1f, speed_of_sound = %.240s ft/s); set clamp_mach = true to "
              "clamp to the table's last Mach instead",
              fmt_g(t, a, 32), fmt_g(m->mach_max, b, 32), tip, fmt_g(v, c, 32), omega / RF_RPM,
              fmt_g(sound, d, 32));
        return RF_DISCARD;
    }
    update_outputs(m);
    return status;
}

/* ---------------------------------------------------------------- the FMU state */
typedef struct {
    unsigned magic;
    unsigned size;
    int blades;
    int engine;
} state_header;

size_t rf_state_size(const rf_model *m) {
    size_t n = sizeof(state_header) + sizeof(rf_dynamic);
    if (m->d.engine) n += 2 * sizeof(double) * (size_t)m->blades;
    for (int i = 0; i < RF_N_VARIABLES; i++)
        if (m->string[i]) n += sizeof(unsigned) + strlen(m->string[i]);
    return n;
}

void rf_state_write(const rf_model *m, unsigned char *out) {
    state_header h = {STATE_MAGIC, (unsigned)rf_state_size(m), m->d.engine ? m->blades : 0, m->d.engine};
    unsigned char *p = out;
    memcpy(p, &h, sizeof h), p += sizeof h;
    memcpy(p, &m->d, sizeof m->d), p += sizeof m->d;
    if (m->d.engine) {
        size_t bs = sizeof(double) * (size_t)m->blades;
        memcpy(p, m->beta, bs), p += bs;
        memcpy(p, m->beta_dot, bs), p += bs;
    }
    for (int i = 0; i < RF_N_VARIABLES; i++) {
        if (!m->string[i]) continue;
        unsigned len = (unsigned)strlen(m->string[i]);
        memcpy(p, &len, sizeof len), p += sizeof len;
        memcpy(p, m->string[i], len), p += len;
    }
}

int rf_state_read(rf_model *m, const unsigned char *in, size_t size) {
    state_header h;
    if (size < sizeof h + sizeof(rf_dynamic)) goto bad;
    memcpy(&h, in, sizeof h);
    if (h.magic != STATE_MAGIC || h.size != size || h.blades < 0 || h.blades > MAX_BLADES) goto bad;
    const unsigned char *p = in + sizeof h, *end = in + size;
    rf_dynamic d;
    memcpy(&d, p, sizeof d), p += sizeof d;
    size_t bs = sizeof(double) * (size_t)h.blades;
    const unsigned char *blade_data = p;
    if (h.engine) {
        if ((size_t)(end - p) < 2 * bs) goto bad;
        p += 2 * bs;
    }
    char *strings[RF_N_VARIABLES] = {0};
    int ok = 1;
    for (int i = 0; i < RF_N_VARIABLES && ok; i++) {
        if (RF_VARIABLES[i].type != RF_STRING) continue;
        unsigned len;
        if ((size_t)(end - p) < sizeof len) { ok = 0; break; }
        memcpy(&len, p, sizeof len), p += sizeof len;
        if ((size_t)(end - p) < len || !(strings[i] = malloc(len + 1))) { ok = 0; break; }
        memcpy(strings[i], p, len), strings[i][len] = '\0', p += len;
    }
    if (!ok || p != end) {
        for (int i = 0; i < RF_N_VARIABLES; i++) free(strings[i]);
        goto bad;
    }
    /* the parameters first: the engine is built again if they are not those it was built with */
    for (int i = 0; i < RF_N_VARIABLES; i++)
        if (strings[i]) free(m->string[i]), m->string[i] = strings[i];
    memcpy(m->d.real, d.real, sizeof d.real);
    memcpy(m->d.integer, d.integer, sizeof d.integer);
    if (!h.engine) {
        free_engine(m);
        m->config_error[0] = '\0';
    } else {
        if (m->d.engine && parameters_changed(m)) free_engine(m);
        if (!m->d.engine) {
            m->config_error[0] = '\0';
            if (build_engine(m) != 0) {
                free_engine(m);
                logf_(m, RF_ERROR, "fmi2SetFMUstate: %.1000s", m->config_error);
                return RF_ERROR;
            }
        }
        if (m->blades != h.blades) {
            logf_(m, RF_ERROR, "fmi2SetFMUstate: the state has %d blades, the rotor %d", h.blades, m->blades);
            return RF_ERROR;
        }
        memcpy(m->beta, blade_data, bs);
        memcpy(m->beta_dot, blade_data + bs, bs);
    }
    m->d = d;
    m->d.engine = h.engine;
    return RF_OK;
bad:
    logf_(m, RF_ERROR, "fmi2SetFMUstate/fmi2DeSerializeFMUstate: not a state of this FMU (%zu bytes)", size);
    return RF_ERROR;
}
