/* rbs/bearing_csv.h — reader of the bearing coefficient table of [bearing] model = table (doc/method.md §3.8):
 * CSV with the header speed,kxx,kxy,kyx,kyy,cxx,cxy,cyx,cyy ('#' comment lines, units in brackets after a
 * name allowed), one row per speed. The core (rbs/bearing_table.h) interpolates it. */
#ifndef RBS_BEARING_CSV_H
#define RBS_BEARING_CSV_H

#include <stddef.h>
#include "rbs/bearing_table.h"
#include "rbs/error.h"

enum { RBS_BEARING_CSV_RAD_S = 0, RBS_BEARING_CSV_RPM = 1 }; /* the unit of the speed column */

/* Read path into a new table (*out, freed by rbs_bearing_table_free; NULL on failure). speed_unit is one of
 * RBS_BEARING_CSV_*; speeds are stored in rad/s. Errors name path:line and the column: the header, 9
 * columns, finite decimal numbers, speed > 0 and strictly increasing, direct stiffnesses kxx, kyy and
 * damping cxx, cyy >= 0, at least 2 rows, no binary content; a missing file is RBS_EIO naming it. */
int rbs_bearing_csv_read(rbs_bearing_table **out, const char *path, int speed_unit, rbs_error *err);

/* The same from a memory buffer (tests, fuzzing); name is used in messages and as the table's file. */
int rbs_bearing_csv_parse(rbs_bearing_table **out, const char *buf, size_t len, const char *name, int speed_unit,
                          rbs_error *err);

#endif
