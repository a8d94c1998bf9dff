/* cmd_pending.c — commands not built yet (temporary; removed as each command lands). */
#include "rbs/cli.h"
static int pending(const char *n) { rbs_cli_errorf("%s: not implemented yet", n); return RBS_EXIT_RUNTIME; }
int rbs_cmd_run(int argc, char **argv) { (void)argc; (void)argv; return pending("run"); }
