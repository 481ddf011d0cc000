#include "rtc_inekf_math.h"

#include <math.h>

void rtc_inekf_cross(const double a[3], const double b[3], double out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

void rtc_inekf_skew(const double w[3], double out[3][3]) {
  out[0][0] = 0.0;   out[0][1] = -w[2]; out[0][2] = w[1];
  out[1][0] = w[2];  out[1][1] = 0.0;   out[1][2] = -w[0];
  out[2][0] = -w[1]; out[2][1] = w[0];  out[2][2] = 0.0;
}

void rtc_inekf_mat3_mul(const double A[3][3], const double B[3][3], double out[3][3]) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      out[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
}

void rtc_inekf_mat3_vec(const double A[3][3], const double x[3], double out[3]) {
  for (int i = 0; i < 3; ++i) out[i] = A[i][0] * x[0] + A[i][1] * x[1] + A[i][2] * x[2];
}

void rtc_inekf_mat3t_vec(const double A[3][3], const double x[3], double out[3]) {
  for (int i = 0; i < 3; ++i) out[i] = A[0][i] * x[0] + A[1][i] * x[1] + A[2][i] * x[2];
}

/* out = c0*I + c1*K + c2*K^2 with K = [phi]x, K2 = K*K precomputed. */
static void poly_k(double c0, double c1, double c2, const double K[3][3],
                   const double K2[3][3], double out[3][3]) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      out[i][j] = (i == j ? c0 : 0.0) + c1 * K[i][j] + c2 * K2[i][j];
}

void rtc_inekf_so3_gammas(const double phi[3], double G0[3][3], double G1[3][3],
                          double G2[3][3]) {
  double K[3][3], K2[3][3];
  rtc_inekf_skew(phi, K);
  rtc_inekf_mat3_mul(K, K, K2);
  const double t2 = phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2];
  double a, b, c, e; /* sin t/t, (1-cos t)/t^2, (t-sin t)/t^3, (t^2+2cos t-2)/(2t^4) */
  if (t2 < 1e-2) {
    /* Taylor series to t^6: truncation < 3e-14 at t = 0.1; the closed forms
     * lose digits to cancellation near 0. */
    const double t4 = t2 * t2, t6 = t4 * t2;
    a = 1.0 - t2 / 6.0 + t4 / 120.0 - t6 / 5040.0;
    b = 0.5 - t2 / 24.0 + t4 / 720.0 - t6 / 40320.0;
    c = 1.0 / 6.0 - t2 / 120.0 + t4 / 5040.0 - t6 / 362880.0;
    e = 1.0 / 24.0 - t2 / 720.0 + t4 / 40320.0 - t6 / 3628800.0;
  } else {
    const double t = sqrt(t2), s = sin(t), co = cos(t);
    a = s / t;
    b = (1.0 - co) / t2;
    c = (t - s) / (t2 * t);
    e = (t2 + 2.0 * co - 2.0) / (2.0 * t2 * t2);
  }
  if (G0) poly_k(1.0, a, b, K, K2, G0);
  if (G1) poly_k(1.0, b, c, K, K2, G1);
  if (G2) poly_k(0.5, c, e, K, K2, G2);
}

void rtc_inekf_so3_normalize(double R[3][3]) {
  double *x = R[0], *y = R[1];
  double n = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  for (int i = 0; i < 3; ++i) x[i] /= n;
  const double d = x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
  for (int i = 0; i < 3; ++i) y[i] -= d * x[i];
  n = sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
  for (int i = 0; i < 3; ++i) y[i] /= n;
  rtc_inekf_cross(x, y, R[2]);
}

int rtc_inekf_chol(double *A, int n, int lda) {
  for (int j = 0; j < n; ++j) {
    double d = A[j * lda + j];
    for (int k = 0; k < j; ++k) d -= A[j * lda + k] * A[j * lda + k];
    if (!(d > 0.0) || !isfinite(d)) return -1; /* also catches NaN */
    const double l = sqrt(d);
    A[j * lda + j] = l;
    for (int i = j + 1; i < n; ++i) {
      double s = A[i * lda + j];
      for (int k = 0; k < j; ++k) s -= A[i * lda + k] * A[j * lda + k];
      A[i * lda + j] = s / l;
    }
  }
  return 0;
}

void rtc_inekf_chol_fwd(const double *L, int n, int lda, double *b) {
  for (int i = 0; i < n; ++i) {
    double s = b[i];
    for (int k = 0; k < i; ++k) s -= L[i * lda + k] * b[k];
    b[i] = s / L[i * lda + i];
  }
}

int rtc_inekf_all_finite(const double *x, int n) {
  for (int i = 0; i < n; ++i)
    if (!isfinite(x[i])) return 0;
  return 1;
}
