/* The AutorotatingRotorNative model: the FMU variables (fmu_variables.h) over the TSM kernel
 * (tsm_kernel.h). No FMI types here: fmi2_cs.c is the FMI 2.0 co-simulation plumbing around it.
 *
 * The model holds every variable's value by value reference, the kernel's arrays for one case,
 * and what a communication step needs (the engine clock's origin, the last finite outputs). Its
 * behaviour is the pythonfmu AutorotatingRotor's (rotor_fmu/fmu/slave.py): same variables, units,
 * input limits, messages, verdicts and step semantics. */
#ifndef ROTOR_MODEL_H
#define ROTOR_MODEL_H

#include <stddef.h>

#include "fmu_variables.h"
#include "tsm_kernel.h"

/* the status numbers of fmi2Status */
enum { RF_OK = 0, RF_WARNING = 1, RF_DISCARD = 2, RF_ERROR = 3, RF_FATAL = 4 };

typedef void (*rf_log_fn)(void *ctx, int status, const char *message);

#define RF_MESSAGE_SIZE 1024
#define RF_PROFILE_MAX 64 /* nodes of a chord or twist table */

/* What changes while the model runs: one flat block (the FMU state is a copy of it plus the
 * per-blade arrays and the strings). */
typedef struct {
    double real[RF_N_VARIABLES]; /* Real inputs and parameters; Real outputs (last finite values) */
    int integer[RF_N_VARIABLES]; /* Integer and Boolean variables */
    double s[TSM_N_STATE];       /* the kernel's state row */
    double u[TSM_N_INPUTS];      /* the kernel's input row */
    double ring[TSM_N_RING * TSM_N_RING_FIELDS];
    double applied[RF_N_INPUTS]; /* the inputs in u, in the FMU's units (NaN: none yet) */
    double t0;                   /* the engine clock's origin (s) */
    int started;                 /* t0 fixed (setupExperiment or the first step) */
    int engine;                  /* the engine is built (after initialization) */
    int reported;                /* the last verdict logged */
} rf_dynamic;

typedef struct {
    rf_dynamic d;
    char *string[RF_N_VARIABLES]; /* String parameters (malloc'd), NULL for other variables */
    /* chord and twist tables of the build rotor (n = 0: the scalar parameter) */
    int chord_nodes, twist_nodes;
    double chord_x[RF_PROFILE_MAX], chord_v[RF_PROFILE_MAX];
    double twist_x[RF_PROFILE_MAX], twist_v[RF_PROFILE_MAX];
    /* the engine (built from the parameters at initialization) */
    double p[TSM_N_PARAMS];
    int blades, elements;
    double *beta, *beta_dot;        /* [blades] */
    double *x, *chord, *twist, *w_lift, *w_drag; /* [elements] */
    tsm_rotor rotor;
    tsm_section section;
    double *sect_alpha, *sect_mach, *sect_cl, *sect_cd;
    double mach_max;                /* the table's last Mach (INFINITY: linear section) */
    int check_mach;                 /* a table and clamp_mach false: Mach beyond it discards */
    double built_real[RF_N_VARIABLES]; /* the parameters the engine was built with */
    int built_integer[RF_N_VARIABLES];
    char *built_string[RF_N_VARIABLES];
    /* the step that may be taken back (Mach beyond the table) */
    double ck_s[TSM_N_STATE], ck_ring[TSM_N_RING * TSM_N_RING_FIELDS];
    double *ck_beta, *ck_beta_dot;
    /* where files are and where messages go */
    char *resources; /* the resources folder, no trailing slash (NULL: unknown) */
    rf_log_fn log;
    void *log_ctx;
    char config_error[RF_MESSAGE_SIZE]; /* why the engine could not be built ("" if it could) */
} rf_model;

/* A new model with the start values of resources/parameters.txt; NULL and *error set if that
 * fails (error holds RF_MESSAGE_SIZE chars). */
rf_model *rf_new(const char *resources, rf_log_fn log, void *log_ctx, char *error);
void rf_free(rf_model *m);
/* Back to the state after rf_new (start values, no engine). Returns RF_OK or RF_ERROR. */
int rf_reset(rf_model *m);

/* Variables by value reference: RF_OK, or RF_ERROR with a logged message. */
int rf_set_real(rf_model *m, unsigned vr, double value);
int rf_set_integer(rf_model *m, unsigned vr, int value, int boolean);
int rf_set_string(rf_model *m, unsigned vr, const char *value);
int rf_get_real(const rf_model *m, unsigned vr, double *value);
int rf_get_integer(const rf_model *m, unsigned vr, int *value, int boolean);
int rf_get_string(const rf_model *m, unsigned vr, const char **value);

void rf_setup_experiment(rf_model *m, double start_time);
/* Build the engine from the parameters (RF_OK; RF_ERROR with a logged message naming the
 * parameter and value when they are not allowed). */
int rf_initialize(rf_model *m);
/* One communication step (rotor_fmu/fmu/slave.py's do_step): RF_OK, RF_WARNING, RF_DISCARD (bad
 * input, Mach beyond the table: the state is as before) or RF_ERROR. */
int rf_do_step(rf_model *m, double t, double h);

/* The FMU state: a self-contained byte block. */
size_t rf_state_size(const rf_model *m);
void rf_state_write(const rf_model *m, unsigned char *out); /* rf_state_size bytes */
/* RF_OK, or RF_ERROR with a logged message (the model is then as before). */
int rf_state_read(rf_model *m, const unsigned char *in, size_t size);

#endif
