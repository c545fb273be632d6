#include "cmds.h"
int cmd_reproduce(int argc, char **argv, const char *command_line) { (void)argc; (void)argv; (void)command_line; return 2; }
