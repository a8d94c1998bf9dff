/* rbs/bearing_table.h — [bearing] model = table: linear bearings from a table of stiffness and damping
 * coefficients against speed (doc/method.md §3.8), the way bearing data come from a bearing code (tilting
 * pad or other). The io layer reads the CSV (rbs_bearing_csv_read, rbs/bearing_csv.h) into the table below;
 * this module interpolates it and is the model's record. */
#ifndef RBS_BEARING_TABLE_H
#define RBS_BEARING_TABLE_H

#include <stddef.h>
#include "rbs/bearing_model.h"
#include "rbs/error.h"

/* The coefficients of one table: row i holds speed[i] [rad/s] (strictly increasing) and kc[8 i .. 8 i + 7] =
 * kxx kxy kyx kyy [N/m], cxx cxy cyx cyy [N s/m] with F = −K q − C q̇ on the journal (q = (X, Y) from the
 * bearing centre); line[i] is the row's line in file. n >= 2. */
typedef struct rbs_bearing_table {
    size_t n;
    double *speed;
    double *kc;
    long *line;
    char file[RBS_BEARING_TEXT_LEN];
} rbs_bearing_table;

/* A table of n rows (zeroed, file ""); *out NULL and RBS_ENOMEM on failure. */
int rbs_bearing_table_new(rbs_bearing_table **out, size_t n, rbs_error *err);
void rbs_bearing_table_free(rbs_bearing_table *t); /* accepts NULL */

/* The eight coefficients at omega [rad/s], linear in speed between the two rows around it (exact at a row:
 * (1 − s) a + s b with s = 0 or 1). Outside [speed[0], speed[n−1]]: RBS_EINVAL naming the file, the lines of
 * the first and last rows and the range in rad/s and rpm. */
int rbs_bearing_table_at(const rbs_bearing_table *t, double omega, double kc[8], rbs_error *err);

/* The model record of [bearing] model = table: params->data is the rbs_bearing_table (read by the io layer);
 * keys file, speed_unit (rad/s or rpm: the unit of the CSV's speed column) and clearance. */
extern const rbs_bearing_type rbs_bearing_type_table;

#endif
