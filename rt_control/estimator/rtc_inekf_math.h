/* Small fixed-size linear algebra and Lie-group helpers for the InEKF.
 * Plain loops over caller-owned arrays; no allocation, no I/O.
 * Matrices are row-major double[3][3] unless said otherwise. */
#ifndef RTC_INEKF_MATH_H
#define RTC_INEKF_MATH_H

#ifdef __cplusplus
extern "C" {
#endif

/* out = a x b (3-vectors). out may alias neither input. */
void rtc_inekf_cross(const double a[3], const double b[3], double out[3]);
/* out = [w]x, the skew-symmetric matrix with [w]x b = w x b. */
void rtc_inekf_skew(const double w[3], double out[3][3]);
/* out = A * B (3x3). out must not alias A or B. */
void rtc_inekf_mat3_mul(const double A[3][3], const double B[3][3], double out[3][3]);
/* out = A * x. out must not alias x. */
void rtc_inekf_mat3_vec(const double A[3][3], const double x[3], double out[3]);
/* out = A^T * x. out must not alias x. */
void rtc_inekf_mat3t_vec(const double A[3][3], const double x[3], double out[3]);

/* The SO(3) "Gamma" functions of the exponential of phi = omega*dt (rad):
 * G0 = Exp(phi), G1 = left Jacobian J_l(phi), G2 = sum_k [phi]x^k/(k+2)!.
 * Exact for constant body rate: integral_0^1 G0(s phi) ds = G1, etc.
 * Any output may be NULL when not needed. Series below |phi| = 0.1 rad. */
void rtc_inekf_so3_gammas(const double phi[3], double G0[3][3], double G1[3][3],
                          double G2[3][3]);

/* Re-orthonormalise a rotation that has drifted by round-off (Gram-Schmidt
 * on the rows; keeps the first row's direction). */
void rtc_inekf_so3_normalize(double R[3][3]);

/* In-place Cholesky A = L L^T of the n x n leading block of A (row stride
 * lda doubles); L is written to the lower triangle, the upper is untouched.
 * Returns 0 on success, -1 if A is not (numerically) positive definite
 * or not finite. n <= lda. */
int rtc_inekf_chol(double *A, int n, int lda);
/* Solve L y = b in place (b has n entries), L from rtc_inekf_chol. */
void rtc_inekf_chol_fwd(const double *L, int n, int lda, double *b);

/* 1 if every one of the n doubles is finite, else 0. */
int rtc_inekf_all_finite(const double *x, int n);

#ifdef __cplusplus
}
#endif
#endif
