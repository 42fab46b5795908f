// The reference backend of conv_kernels.h: the formulas as loops, accumulated in double.
#include "core/generator/neural/conv_kernels.h"

#include <vector>

#include "core/util/parallel.h"

namespace gaia {
namespace {

class ReferenceConv : public ConvExecutor {
 public:
  explicit ReferenceConv(const ConvShape& s) : s_(s) {}

  void Run(const float* x, const float* weight, float* y, ThreadPool* pool) override {
    if (s_.kind == ConvKind::kConv3x3) {
      ForChunks(pool, s_.h, 1, [&](int begin, int end) { Conv(x, weight, y, begin, end); });
    } else {
      ForChunks(pool, s_.out_h(), 1, [&](int begin, int end) { Deconv(x, weight, y, begin, end); });
    }
  }

 private:
  // Output rows [row_begin, row_end) of the 3×3 cross-correlation, zero padding 1.
  void Conv(const float* x, const float* weight, float* y, int row_begin, int row_end) const {
    for (int oy = row_begin; oy < row_end; ++oy) {
      for (int ox = 0; ox < s_.w; ++ox) {
        for (int o = 0; o < s_.cout; ++o) {
          double acc = 0.0;
          for (int ky = 0; ky < 3; ++ky) {
            const int iy = oy + ky - 1;
            if (iy < 0 || iy >= s_.h) continue;
            for (int kx = 0; kx < 3; ++kx) {
              const int ix = ox + kx - 1;
              if (ix < 0 || ix >= s_.w) continue;
              const float* px = x + (static_cast<size_t>(iy) * s_.w + ix) * s_.cin;
              for (int i = 0; i < s_.cin; ++i) acc += static_cast<double>(weight[((static_cast<size_t>(o) * s_.cin + i) * 3 + ky) * 3 + kx]) * px[i];
            }
          }
          y[(static_cast<size_t>(oy) * s_.w + ox) * s_.cout + o] = static_cast<float>(acc);
        }
      }
    }
  }

  // Output rows [row_begin, row_end) of the stride-2 transposed conv, gathered: output (Y, X)
  // receives x[i, j]·W''[·, ·, Y−2i, X−2j] for taps in range.
  void Deconv(const float* x, const float* weight, float* y, int row_begin, int row_end) const {
    for (int oy = row_begin; oy < row_end; ++oy) {
      for (int ox = 0; ox < s_.out_w(); ++ox) {
        for (int o = 0; o < s_.cout; ++o) {
          double acc = 0.0;
          for (int ky = 0; ky < 3; ++ky) {
            if ((oy - ky) % 2 != 0 || oy - ky < 0 || (oy - ky) / 2 >= s_.h) continue;
            const int iy = (oy - ky) / 2;
            for (int kx = 0; kx < 3; ++kx) {
              if ((ox - kx) % 2 != 0 || ox - kx < 0 || (ox - kx) / 2 >= s_.w) continue;
              const int ix = (ox - kx) / 2;
              const float* px = x + (static_cast<size_t>(iy) * s_.w + ix) * s_.cin;
              for (int c = 0; c < s_.cin; ++c) acc += static_cast<double>(weight[((static_cast<size_t>(o) * s_.cin + c) * 3 + ky) * 3 + kx]) * px[c];
            }
          }
          y[(static_cast<size_t>(oy) * s_.out_w() + ox) * s_.cout + o] = static_cast<float>(acc);
        }
      }
    }
  }

  ConvShape s_;
};

class ReferenceBackend : public ConvBackend {
 public:
  std::string_view name() const override { return "reference"; }
  std::unique_ptr<ConvExecutor> NewExecutor(const ConvShape& shape) const override {
    return std::make_unique<ReferenceConv>(shape);
  }
};

}  // namespace

std::unique_ptr<ConvBackend> NewReferenceConvBackend() { return std::make_unique<ReferenceBackend>(); }

}  // namespace gaia
