/* cmds.h -- the subcommands of the stickslip program, and option parsers
 * they share. */
#ifndef SS_CLI_CMDS_H
#define SS_CLI_CMDS_H

#include "stickslip/stickslip.h"

int cmd_trajectory(int argc, char **argv, const char *command_line);
int cmd_reproduce(int argc, char **argv, const char *command_line);
int cmd_section(int argc, char **argv, const char *command_line);
int cmd_bifurcation(int argc, char **argv, const char *command_line);
int cmd_lyapunov(int argc, char **argv, const char *command_line);
int cmd_fixed_point(int argc, char **argv, const char *command_line);
int cmd_lyapunov_sweep(int argc, char **argv, const char *command_line);

/* --set NAME=VALUE, --method, --jacobian; 0 or -1 after a message. */
int opts_model_set(ss_params *p, const char *arg);
int opts_method(const char *arg, const ss_stepper_type **type);
int opts_jacobian(const char *arg, int *jac);
/* The largest --skip and --keep (section, bifurcation): 1e9 crossings.  A
 * crossing of V1 = 0 comes about every 30 time units (~30 oscillations in
 * 1000), so 1e9 of them is 3e10 time units -- months of CPU at RK4's h =
 * 0.001 -- far beyond any run, while skip + keep <= 2e9 < 2^31 - 1 cannot
 * overflow a long, and keep x 9 doubles per value stays far from size_t's
 * limit. */
#define SECTION_MAX_COUNT 1000000000L

/* --var, --direction (cmd_section.c). */
int opts_section_var(const char *arg, size_t *comp);
int opts_direction(const char *arg, int *dir);
const char *direction_name(int dir);

#endif
