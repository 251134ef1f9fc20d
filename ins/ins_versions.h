/*
 * ins_versions.h - the versions of the libraries the numerical core links,
 * as they report themselves at run time (for run.json).
 */
#ifndef INS_VERSIONS_H
#define INS_VERSIONS_H

/* FFTW's fftw_version ("fftw-3.3.10-sse2-avx"). */
const char *ins_version_fftw(void);
/* GSL's gsl_version ("2.7.1"). */
const char *ins_version_gsl(void);
/* GeographicLib's GEOGRAPHICLIB_VERSION_STRING ("2.1.2", from its headers at build time). */
const char *ins_version_geographiclib(void);

#endif
