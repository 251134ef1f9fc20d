/* ins_versions.c - library versions (see ins_versions.h). */
#include "ins_versions.h"

#include <fftw3.h>
#include <gsl/gsl_version.h>

#include "ins_geo.h"

const char *ins_version_fftw(void)
{
    return fftw_version;
}

const char *ins_version_gsl(void)
{
    return gsl_version;
}

const char *ins_version_geographiclib(void)
{
    return ins_geo_version();
}
