#pragma once
// Dense-layer kernels sized for small layers (5 -> 13 -> 3 up to 150 -> 64 -> 64
// -> 4), the engine under mlp.cpp. Measurements: docs/benchmarks.md; the fixed
// summation order and why results are bit-identical per build:
// plugins/double_bp_q/README.md, "Precision and instruction sets".
//
// Layout: a "panel" is a features x batch block stored row by row, with the
// batch contiguous: element (f, i) at p[f * ld + i], where ld (elements) is a
// multiple of kLanes<T>. Kernels work on whole tiles of kLanes<T> samples, so
// the columns past the batch up to the next tile boundary are computed as
// well: callers keep those columns finite (loadPanel zero-pads them) and their
// gradients zero, so they add nothing to any reduction.
//
// Determinism: results are bit-identical per build (no fused multiply-add:
// -ffp-contract=off, CMakeLists.txt); denseOne computes the same bits as a
// column of panelProduct. Thread safety: pure functions on caller-owned
// memory; no allocation.
#include <cmath>
#include <cstddef>
#include <cstring>

#include "qplan/instruction_set.hpp"

namespace qplan::nn::dense {

// One tile is one vector register of the target: 16 bytes (SSE2, the
// portable build), 32 (AVX) or 64 (AVX-512). panelProduct computes
// kRowBlock output rows on kTileBlock tiles together, so each loaded input
// tile serves kRowBlock rows and each broadcast weight kTileBlock tiles, with
// the accumulators in registers (SSE2 and AVX have 16, AVX-512 32).
#if defined(__AVX512F__)
inline constexpr int kTileBytes = 64;
inline constexpr int kRowBlock = 8;
#elif defined(__AVX__)
inline constexpr int kTileBytes = 32;
inline constexpr int kRowBlock = 4;
#else
inline constexpr int kTileBytes = 16;
inline constexpr int kRowBlock = 4;
#endif
inline constexpr int kTileBlock = 2;
// SSE2 has no broadcasting load (AVX's vbroadcastsd is one).
inline constexpr bool kPackWeights = kTileBytes == 16;
// The instruction set these kernels are compiled for (and so run: there is
// no run-time dispatch), by the same predefined macros as kTileBytes.
inline constexpr const char* kIsa = kCompiledInstructionSet;

template <class T>
struct TileOf;
template <>
struct TileOf<double> {
  typedef double type __attribute__((vector_size(kTileBytes)));
};
template <>
struct TileOf<float> {
  typedef float type __attribute__((vector_size(kTileBytes)));
};
template <class T>
using Tile = typename TileOf<T>::type;
template <class T>
inline constexpr int kLanes = static_cast<int>(kTileBytes / sizeof(T));

/// Smallest multiple of kLanes<T> that is >= n.
template <class T>
inline int paddedWidth(int n) {
  return (n + kLanes<T> - 1) / kLanes<T> * kLanes<T>;
}

template <class T>
inline Tile<T> load(const T* p) {
  Tile<T> v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class T>
inline void store(T* p, const Tile<T>& v) {
  std::memcpy(p, &v, sizeof v);
}
template <class T>
inline Tile<T> splat(T s) {
  return Tile<T>{} + s;  // the scalar operand is broadcast
}
/// Lanes 0, 1, ... added in order.
template <class T>
inline T laneSum(const Tile<T>& v) {
  T s = v[0];
  for (int j = 1; j < kLanes<T>; ++j) s += v[j];
  return s;
}

/// v where h > 0, else +0 (bit masks, no branches).
template <class T>
inline Tile<T> keepWherePositive(const Tile<T>& v, const Tile<T>& h) {
  const auto positive = h > splat(T(0));
  using Mask = decltype(positive);
  return (Tile<T>)((Mask)v & positive);
}
/// v where h > 0, else w.
template <class T>
inline Tile<T> selectWherePositive(const Tile<T>& h, const Tile<T>& v, const Tile<T>& w) {
  const auto positive = h > splat(T(0));
  using Mask = decltype(positive);
  return (Tile<T>)(((Mask)v & positive) | ((Mask)w & ~positive));
}

// Activations: apply(z) on one value (denseOne), applyTile(z) on a tile with
// the same result per lane, and slopeTile(h, delta): delta *= f'(z), written
// through h = f(z) so the backward pass needs only the stored activations.
struct Linear {
  template <class T>
  static T apply(T z) {
    return z;
  }
  template <class T>
  static void applyTile(Tile<T>&) {}
};
struct Relu {
  template <class T>
  static T apply(T z) {
    return z > T(0) ? z : T(0);
  }
  template <class T>
  static void applyTile(Tile<T>& z) {
    z = keepWherePositive<T>(z, z);
  }
  template <class T>
  static void slopeTile(const Tile<T>& h, Tile<T>& delta) {
    delta = keepWherePositive<T>(delta, h);
  }
};
struct LeakyRelu {
  static constexpr double kLeak = 0.01;
  template <class T>
  static T apply(T z) {
    return z > T(0) ? z : T(kLeak) * z;
  }
  template <class T>
  static void applyTile(Tile<T>& z) {
    z = selectWherePositive<T>(z, z, splat(T(kLeak)) * z);
  }
  template <class T>
  static void slopeTile(const Tile<T>& h, Tile<T>& delta) {
    delta = selectWherePositive<T>(h, delta, splat(T(kLeak)) * delta);
  }
};
struct Tanh {
  template <class T>
  static T apply(T z) {
    return std::tanh(z);
  }
  template <class T>
  static void applyTile(Tile<T>& z) {
    for (int j = 0; j < kLanes<T>; ++j) z[j] = std::tanh(z[j]);
  }
  template <class T>
  static void slopeTile(const Tile<T>& h, Tile<T>& delta) {
    delta *= splat(T(1)) - h * h;
  }
};
struct Sigmoid {
  template <class T>
  static T apply(T z) {
    return T(1) / (T(1) + std::exp(-z));
  }
  template <class T>
  static void applyTile(Tile<T>& z) {
    for (int j = 0; j < kLanes<T>; ++j) z[j] = apply(z[j]);
  }
  template <class T>
  static void slopeTile(const Tile<T>& h, Tile<T>& delta) {
    delta *= h * (splat(T(1)) - h);
  }
};

/// Epilogue of a forward layer: y = Act(z).
template <class Act, class T>
struct Activate {
  void operator()(int /*row*/, int /*tile*/, Tile<T>& z) const { Act::template applyTile<T>(z); }
};

/// Epilogue of a backward layer: delta *= f'(z) via the layer's activations h
/// (a panel with stride ld).
template <class Act, class T>
struct TimesSlope {
  const T* h;
  std::ptrdiff_t ld;
  void operator()(int row, int tile, Tile<T>& delta) const {
    const Tile<T> hv = load(h + row * ld + static_cast<std::ptrdiff_t>(tile) * kLanes<T>);
    Act::template slopeTile<T>(hv, delta);
  }
};

/// Weights of a panelProduct, a(r, c) = a[r * row_stride + c * col_stride];
/// with kPackWeights also as broadcast tiles in `packed` (tile of (r, c) at
/// packed[(r * cols + c) * kLanes]), filled once per product: SSE2 has no
/// broadcasting load, so a shuffle per weight and tile block would otherwise
/// compete with the arithmetic.
template <class T>
struct ProductWeights {
  const T* a;
  std::ptrdiff_t row_stride, col_stride;
  int cols;
  const T* packed;
  Tile<T> at(int r, int c) const {
    if constexpr (kPackWeights)
      return load(packed + (static_cast<std::ptrdiff_t>(r) * cols + c) * kLanes<T>);
    else
      return splat(a[r * row_stride + c * col_stride]);
  }
};

/// Scratch elements panelProduct needs for a rows x cols weight matrix.
template <class T>
inline std::size_t packedWeightsSize(int rows, int cols) {
  return kPackWeights ? static_cast<std::size_t>(rows) * cols * kLanes<T> : 0;
}

template <int R, int C, class T, class Epilogue>
inline void productBlock(const ProductWeights<T>& w, int r0, const T* bias, const T* x,
                         std::ptrdiff_t ld, int t0, T* y, const Epilogue& epilogue) {
  const std::ptrdiff_t offset = static_cast<std::ptrdiff_t>(t0) * kLanes<T>;
  Tile<T> acc[R][C];
  for (int i = 0; i < R; ++i)
    for (int j = 0; j < C; ++j) acc[i][j] = splat(bias ? bias[r0 + i] : T(0));
  for (int c = 0; c < w.cols; ++c) {
    Tile<T> xv[C];
    for (int j = 0; j < C; ++j) xv[j] = load(x + c * ld + offset + j * kLanes<T>);
    for (int i = 0; i < R; ++i) {
      const Tile<T> wv = w.at(r0 + i, c);
      for (int j = 0; j < C; ++j) acc[i][j] += wv * xv[j];
    }
  }
  for (int i = 0; i < R; ++i)
    for (int j = 0; j < C; ++j) {
      epilogue(r0 + i, t0 + j, acc[i][j]);
      store(y + (r0 + i) * ld + offset + j * kLanes<T>, acc[i][j]);
    }
}

template <int C, class T, class Epilogue>
inline void productTiles(const ProductWeights<T>& w, int rows, const T* bias, const T* x,
                         std::ptrdiff_t ld, int t0, T* y, const Epilogue& epilogue) {
  int r = 0;
  for (; r + kRowBlock <= rows; r += kRowBlock)
    productBlock<kRowBlock, C>(w, r, bias, x, ld, t0, y, epilogue);
  for (; r < rows; ++r) productBlock<1, C>(w, r, bias, x, ld, t0, y, epilogue);
}

/// y(r, :) = epilogue(bias(r) + sum_c a(r, c) * x(c, :)) for r < rows, on the
/// first `tiles` tiles. a(r, c) = a[r * row_stride + c * col_stride] (so a
/// column-major W is (1, rows) and its transpose (rows_of_W, 1)); bias may be
/// null (0). x: cols x ld panel, y: rows x ld panel, not overlapping x.
/// scratch: packedWeightsSize(rows, cols) elements (may be null if that is 0).
template <class T, class Epilogue>
void panelProduct(const T* a, int rows, int cols, std::ptrdiff_t row_stride,
                  std::ptrdiff_t col_stride, const T* bias, const T* x, std::ptrdiff_t ld,
                  int tiles, T* y, T* scratch, const Epilogue& epilogue) {
  if constexpr (kPackWeights) {
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c)
        store(scratch + (static_cast<std::ptrdiff_t>(r) * cols + c) * kLanes<T>,
              splat(a[r * row_stride + c * col_stride]));
  }
  const ProductWeights<T> w{a, row_stride, col_stride, cols, scratch};
  int t = 0;
  for (; t + kTileBlock <= tiles; t += kTileBlock)
    productTiles<kTileBlock>(w, rows, bias, x, ld, t, y, epilogue);
  for (; t < tiles; ++t) productTiles<1>(w, rows, bias, x, ld, t, y, epilogue);
}

template <int R, int K, class T>
inline void gradientBlock(const T* d, int r0, int rows, const T* x, int c0, std::ptrdiff_t ld,
                          int tiles, T* dw) {
  Tile<T> acc[R][K];
  for (int i = 0; i < R; ++i)
    for (int k = 0; k < K; ++k) acc[i][k] = splat(T(0));
  for (int t = 0; t < tiles; ++t) {
    const std::ptrdiff_t offset = static_cast<std::ptrdiff_t>(t) * kLanes<T>;
    Tile<T> xv[K];
    for (int k = 0; k < K; ++k) xv[k] = load(x + (c0 + k) * ld + offset);
    for (int i = 0; i < R; ++i) {
      const Tile<T> dv = load(d + (r0 + i) * ld + offset);
      for (int k = 0; k < K; ++k) acc[i][k] += dv * xv[k];
    }
  }
  for (int i = 0; i < R; ++i)
    for (int k = 0; k < K; ++k)
      dw[(r0 + i) + static_cast<std::ptrdiff_t>(c0 + k) * rows] = laneSum<T>(acc[i][k]);
}

template <int R, class T>
inline void gradientRows(const T* d, int r0, int rows, const T* x, int cols, std::ptrdiff_t ld,
                         int tiles, T* dw, T* db) {
  int c = 0;
  for (; c + kTileBlock <= cols; c += kTileBlock)
    gradientBlock<R, kTileBlock>(d, r0, rows, x, c, ld, tiles, dw);
  for (; c < cols; ++c) gradientBlock<R, 1>(d, r0, rows, x, c, ld, tiles, dw);
  for (int i = 0; i < R; ++i) {
    Tile<T> acc = splat(T(0));
    for (int t = 0; t < tiles; ++t)
      acc += load(d + (r0 + i) * ld + static_cast<std::ptrdiff_t>(t) * kLanes<T>);
    db[r0 + i] = laneSum<T>(acc);
  }
}

/// dw (column-major rows x cols) = d * x^T and db (rows) = d * 1 over the
/// first `tiles` tiles; d: rows x ld panel, x: cols x ld panel. Blocks of
/// kRowBlock rows by kTileBlock columns share their loads.
template <class T>
void panelGradient(const T* d, int rows, const T* x, int cols, std::ptrdiff_t ld, int tiles, T* dw,
                   T* db) {
  int r = 0;
  for (; r + kRowBlock <= rows; r += kRowBlock)
    gradientRows<kRowBlock>(d, r, rows, x, cols, ld, tiles, dw, db);
  for (; r < rows; ++r) gradientRows<1>(d, r, rows, x, cols, ld, tiles, dw, db);
}

/// The panel of n samples stored column-wise (sample i's feature f at
/// src[f + i * src_stride]), converted to T, columns n..tiles*kLanes zeroed.
template <class T>
void loadPanel(const double* src, int rows, int n, std::ptrdiff_t src_stride, T* dst,
               std::ptrdiff_t ld, int tiles) {
  // Blocks of 16 samples: each read stream is a sample's column, each write
  // a run of 16 consecutive elements (a cache line or more) of a feature row.
  constexpr int kBlock = 16;
  int i = 0;
  for (; i + kBlock <= n; i += kBlock)
    for (int f = 0; f < rows; ++f)
      for (int j = 0; j < kBlock; ++j)
        dst[f * ld + i + j] = static_cast<T>(src[f + (i + j) * src_stride]);
  for (; i < n; ++i)
    for (int f = 0; f < rows; ++f) dst[f * ld + i] = static_cast<T>(src[f + i * src_stride]);
  const int end = tiles * kLanes<T>;
  for (int f = 0; f < rows; ++f)
    for (int k = n; k < end; ++k) dst[f * ld + k] = T(0);
}

/// One sample: y = Act(b + W x), W column-major (out x in), summed in the
/// same order as panelProduct (bias, then inputs 0, 1, ...). The outputs
/// run in the vector lanes (a column of W is contiguous), kOneBlock tiles of
/// outputs at a time so their chains overlap; each lane still adds bias,
/// then w(o, 0) x(0), w(o, 1) x(1), ... one multiply and one add at a time,
/// so the bits are those of the scalar loop and of a panelProduct column.
inline constexpr int kOneBlock = 4;
template <class Act, class T>
void denseOne(const T* w, int out, int in, const T* b, const T* x, T* y) {
  constexpr int L = kLanes<T>;
  const auto column = [&](int k) { return w + static_cast<std::ptrdiff_t>(k) * out; };
  int o = 0;
  for (; o + kOneBlock * L <= out; o += kOneBlock * L) {
    Tile<T> acc[kOneBlock];
    for (int t = 0; t < kOneBlock; ++t) acc[t] = load(b + o + t * L);
    for (int k = 0; k < in; ++k) {
      const Tile<T> xk = splat(x[k]);
      const T* c = column(k) + o;
      for (int t = 0; t < kOneBlock; ++t) acc[t] += load(c + t * L) * xk;
    }
    for (int t = 0; t < kOneBlock; ++t)
      for (int j = 0; j < L; ++j) y[o + t * L + j] = Act::apply(acc[t][j]);
  }
  for (; o + L <= out; o += L) {
    Tile<T> acc = load(b + o);
    for (int k = 0; k < in; ++k) acc += load(column(k) + o) * splat(x[k]);
    for (int j = 0; j < L; ++j) y[o + j] = Act::apply(acc[j]);
  }
  for (; o < out; ++o) {
    T z = b[o];
    for (int k = 0; k < in; ++k) z += column(k)[o] * x[k];
    y[o] = Act::apply(z);
  }
}

}  // namespace qplan::nn::dense
