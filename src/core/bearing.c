/* bearing.c — Capone's closed-form force of the short (Ocvirk) journal bearing with a half (Gümbel) film,
 * G. Capone, "Orbital motions of rigid symmetric rotor supported on journal bearings", La Meccanica
 * Italiana 199 (1986); as given in SPEC §3.5 with the robust α = atan2(y + 2x', x − 2y') − π.
 *
 * With r = √((x−2y')² + (y+2x')²): cos α = −(x−2y')/r, sin α = −(y+2x')/r, so no sin/cos is called.
 * Checks (tests/test_bearing.c): quadrature of the Ocvirk pressure, static limits
 * fx = −4ε²/(1−ε²)², fy = πε/(1−ε²)^{3/2} at (x, y) = (ε, 0).
 * Centre (ρ → 0, a vertical rotor's equilibrium): w and v are bounded by ρ, so G, V, S stay finite and the
 * only 0/0 is r = 0 (squeeze and wedge cancel), whose limit is f = 0; near the centre
 * f = (−π(y + 2x'), π(x − 2y')) + O(ρ r) (checked in tests/test_rotor.c). */
#include "rbs/bearing.h"

#include <math.h>

int rbs_bearing_force_dimless(double x, double y, double xp, double yp, double *fx, double *fy)
{
    const double rho2 = x * x + y * y;
    if (!(rho2 < 1.0)) {
        *fx = 0.0;
        *fy = 0.0;
        return 1;
    }
    const double ax = x - 2.0 * yp, ay = y + 2.0 * xp;
    const double r = sqrt(ax * ax + ay * ay);
    if (r == 0.0) { /* squeeze and wedge cancel: no pressure anywhere */
        *fx = 0.0;
        *fy = 0.0;
        return 0;
    }
    const double ca = -ax / r, sa = -ay / r;
    const double u = 1.0 - rho2, su = sqrt(u);
    const double w = y * ca - x * sa;      /* y cos α − x sin α */
    const double v = x * ca + y * sa;      /* x cos α + y sin α */
    const double G = 2.0 / su * (M_PI_2 + atan(w / su));
    const double V = (2.0 + w * G) / u;
    const double S = v / (1.0 - v * v);
    const double pre = -r / u;
    *fx = pre * (3.0 * x * V - sa * G - 2.0 * ca * S);
    *fy = pre * (3.0 * y * V + ca * G - 2.0 * sa * S);
    return 0;
}

double rbs_bearing_scale(const rbs_bearing_params *b, double omega)
{
    const double Rc = b->radius / b->clearance, ld = b->length / (2.0 * b->radius);
    return b->viscosity * omega * b->radius * b->length * Rc * Rc * ld * ld;
}

int rbs_bearing_force(const rbs_bearing_params *b, double omega, double X, double Y, double Xd, double Yd,
                      double *Fx, double *Fy)
{
    const double c = b->clearance, cw = c * omega;
    double fx, fy;
    int contact = rbs_bearing_force_dimless(X / c, Y / c, Xd / cw, Yd / cw, &fx, &fy);
    const double s = rbs_bearing_scale(b, omega);
    *Fx = s * fx;
    *Fy = s * fy;
    return contact;
}
