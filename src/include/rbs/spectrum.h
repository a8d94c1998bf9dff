/* rbs/spectrum.h — amplitude spectra of uniformly sampled signals with FFTW3 (doc/method.md §5): mean removed,
 * Hann window, real-to-complex transform, scaled so that a pure sine of amplitude A on a bin reads A.
 * Plan once per length (rbs_spectrum_new), execute many times (rbs_spectrum_amplitude). */
#ifndef RBS_SPECTRUM_H
#define RBS_SPECTRUM_H

#include <stddef.h>
#include "rbs/error.h"

typedef struct rbs_spectrum rbs_spectrum;

/* Plan for signals of n samples (n >= 8). FFTW's planner is not thread-safe: this call serialises
 * itself (OpenMP critical section); execution is thread-safe on distinct objects. */
int rbs_spectrum_new(rbs_spectrum **out, size_t n, rbs_error *err);
void rbs_spectrum_free(rbs_spectrum *s);

/* Number of bins n/2 + 1; bin k is at k / (n·dt) cycles per unit time. */
size_t rbs_spectrum_bins(const rbs_spectrum *s);
size_t rbs_spectrum_length(const rbs_spectrum *s);

/* Amplitude spectrum of x (n samples) into amp (bins values). Never allocates. */
void rbs_spectrum_amplitude(rbs_spectrum *s, const double *x, double *amp);

/* Full spectrum (Bently Nevada practice; doc/method.md §5) of the complex signal z = x + i·y (n samples of x
 * and y): both means removed, the same Hann window, complex DFT (FFTW). amp[m + k] for k = −m .. m (2m + 1
 * values) is |Z_k| / Σw: a forward circular whirl r·e^{+iωt} on bin k reads r at +k, a backward one at −k, so
 * an ellipse x = a cos ωt, y = b sin ωt reads (a + b)/2 at +k and |a − b|/2 at −k. Bin k is at order
 * k / revolutions of the sampled window. m <= n/2 − 1 (clamped). Never allocates. */
void rbs_spectrum_full(rbs_spectrum *s, const double *x, const double *y, size_t m, double *amp);

#endif
