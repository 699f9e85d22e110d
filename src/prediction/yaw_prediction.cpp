#include "cpwalk/prediction/yaw_prediction.hpp"

#include "cpwalk/core/check.hpp"

namespace cpwalk {

YawPrediction::YawPrediction(double T, int max_samples) : n_max_(max_samples) {
  require_positive("sampling_time", T);
  require_int_range("max_samples", max_samples, 1, 100000);
  A_ << 1, T, T * T / 2, 0, 1, T, 0, 0, 1;  // eq. (5)
  B_ << T * T * T / 6, T * T / 2, T;
  const int N = n_max_;
  S_th_.setZero(N, 3);
  S_dth_.setZero(N, 3);
  U_th_.setZero(N, N);
  U_dth_.setZero(N, N);
  Mat3 Ak = A_;
  Vec3 AkB = B_;
  for (int i = 0; i < N; ++i) {  // eq. (6), built as eq. (2)
    S_th_.row(i) = Ak.row(0);
    S_dth_.row(i) = Ak.row(1);
    for (int j = 0; j + i < N; ++j) {
      U_th_(i + j, j) = AkB(0);
      U_dth_(i + j, j) = AkB(1);
    }
    Ak = A_ * Ak;
    AkB = A_ * AkB;
  }
}

}  // namespace cpwalk
