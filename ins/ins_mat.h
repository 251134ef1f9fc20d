/*
 * ins_mat.h - the dense row-major matrix product the numerical core shares
 * (the exact linear prediction, the initial-error covariance, the EKF).
 */
#ifndef INS_MAT_H
#define INS_MAT_H

/*
 * ins_mat_mul - c[r×q] = a[r×p]·b[p×q], row-major; each element summed
 * over k in increasing order (the same bits wherever it is called). c must
 * not alias a or b.
 */
void ins_mat_mul(const double *a, const double *b, double *c, int r, int p, int q);

#endif
