/* rbs/number.h — the one rule for numbers read from input files (the variant INI and the samples CSV):
 * decimal notation only, [+-]digits[.digits][(e|E)[+-]digits] (".5" and "5." too) with blanks around it;
 * hexadecimal ("0x1p3"), "inf", "nan" and anything else refused; a value beyond the largest double
 * (overflow) or one whose nonzero digits round to 0 (underflow below the smallest subnormal, 4.9e-324)
 * refused; subnormal values (below the smallest normal double, 2.2e-308) are finite numbers like any
 * other. The callers then apply their own ranges. */
#ifndef RBS_NUMBER_H
#define RBS_NUMBER_H

enum {
    RBS_NUMBER_OK = 0,     /* = RBS_OK: every parse helper returns 0 on success, a nonzero reason or status else */
    RBS_NUMBER_SYNTAX,     /* not a number in decimal notation (empty, letters, "1.2.3", ...) */
    RBS_NUMBER_HEX,        /* hexadecimal notation */
    RBS_NUMBER_NONFINITE,  /* "inf", "infinity", "nan" */
    RBS_NUMBER_OVERFLOW,   /* larger in magnitude than DBL_MAX */
    RBS_NUMBER_UNDERFLOW   /* nonzero, but smaller than the smallest double: it would read as 0 */
};

/* Parse the whole of s (leading and trailing blanks allowed) into *out (set only on RBS_NUMBER_OK).
 * Returns one of RBS_NUMBER_*. */
int rbs_number_parse(const char *s, double *out);

/* What is wrong, as the end of a sentence "<key> = "<text>" ...": e.g. "is not a finite number",
 * "overflows (larger than the largest double, 1.798e+308)". "" for RBS_NUMBER_OK. */
const char *rbs_number_problem(int code);

#endif
