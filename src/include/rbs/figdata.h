/* rbs/figdata.h — the data behind each exported figure as CSV text (src/io/figdata.c; `rbsreport figures
 * --data`), and the bearing and seal coefficient tables other rotordynamics tools read (header
 * speed,kxx,kxy,kyx,kyy,cxx,cxy,cyx,cyy). Numbers only from rbs_results: the table a figure draws, one
 * row per plotted point or per speed, SI units (speeds rad/s, displacements in clearance units as the
 * figures), empty fields where the value is not available (NaN). */
#ifndef RBS_FIGDATA_H
#define RBS_FIGDATA_H

#include <stddef.h>

#include "rbs/error.h"
#include "rbs/file.h"
#include "rbs/results.h"

/* The tables, one per figure family (the cli maps its figure kinds to these). */
enum {
    RBS_FIGDATA_BIFURCATION = 0, /* method: branch,speed,k,x1,y1,x2,y2 (Poincaré points, run-up and coast-down) */
    RBS_FIGDATA_AMPLITUDE,       /* both: method,speed,amp_x1,amp_y1,amp_x2,amp_y2,y1_1x,y2_1x */
    RBS_FIGDATA_CASCADE,         /* method, coord: speed,<order>... (amplitude spectra of Y1 or Y2, wide) */
    RBS_FIGDATA_FULL_CASCADE,    /* method, coord: speed,<signed order>... (full spectra of x + iy, wide) */
    RBS_FIGDATA_SPECTRUM_MAP,    /* coord: method,speed,<order>... */
    RBS_FIGDATA_SPEED,           /* method, hist: rev,x1,y1,x2,y2,dx1,dy1,dx2,dy2 (the time history) */
    RBS_FIGDATA_SURFACES,        /* eps,rpm,v_z,z,tau (the samples the RBF surfaces are fitted to) */
    RBS_FIGDATA_CAMPBELL,        /* method,speed,mode,wd,logdec,max_re */
    RBS_FIGDATA_EVENTS,          /* method,event,speed */
    RBS_FIGDATA_BODE,            /* method,speed,x1..y3 (|response|/c), phase_x1..phase_y3 [rad] */
    RBS_FIGDATA_COEFFICIENTS,    /* method,speed,seal_K..seal_wfr,bearing2_kxx..bearing3_cyy */
    RBS_FIGDATA_WHIRL,           /* method,speed,disk/journal dominant line order and amplitude, full-spectrum
                                    signed order (> 0 forward) */
    RBS_FIGDATA_FLOQUET,         /* method,speed,status,period,max_abs,crit_arg,mu_re_1..12,mu_im_1..12 */
    RBS_FIGDATA_OPERATING,       /* method: roles,speed,rev,x1,y1,x2,y2 (the orbits at the operating speeds,
                                    rbs_sweep_operating_histories; roles e.g. "MCS|trip") */
    RBS_FIGDATA_COEFF_TABLE,     /* method: point,speed,element,from_speed,to_speed,kxx..cyy at the operating
                                    speeds (rbs_analysis_coeffs_at; SI units) */
    RBS_FIGDATA_SCHEMATIC,       /* station,quantity,symbol,value,unit: the parameters the rotor schematic draws
                                    (SI; empty value where the results do not record it) */
    RBS_FIGDATA_N
};

/* Append the CSV (header line, then rows; '\n' line ends) of table to out. method: RBS_METHOD_* or -1 for
 * both; coord: 0 disk, 1 journal; hist: index into methods[method].hist. RBS_EINVAL for a table, method or
 * history that is not in the results. */
int rbs_figdata_csv(const rbs_results *r, int table, int method, int coord, size_t hist, rbs_buf *out,
                    rbs_error *err);

/* The 8-coefficient table of one element of one method against speed: header
 * "speed,kxx,kxy,kyx,kyy,cxx,cxy,cyx,cyy", speed [rad/s], stiffness [N/m], damping [N s/m], F = −K q − C q̇,
 * at the static equilibrium of each swept speed. element 0: the seal (isotropic Muszynska form from the stored
 * K, k, C, c: kxx = kyy = K, kxy = −kyx = k, cxx = cyy = C, cxy = −cyx = c), 1: bearing 2, 2: bearing 3
 * (Capone film, central differences). Speeds without linear coefficients are left out. */
#define RBS_FIGDATA_COEFF_HEADER "speed,kxx,kxy,kyx,kyy,cxx,cxy,cyx,cyy"
int rbs_figdata_coeff_table(const rbs_results *r, int method, int element, rbs_buf *out, rbs_error *err);
extern const char *const RBS_FIGDATA_ELEMENTS[3]; /* "seal", "bearing2", "bearing3" */

#endif
