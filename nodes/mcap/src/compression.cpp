#include "compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <stdexcept>

namespace fcs::mcap::detail {

namespace {
// zstd's default level 3: about 4x on our samples at a fraction of a core.
constexpr int kZstdLevel = 3;
}  // namespace

Codec::Codec() {
  zstd_c_ = ZSTD_createCCtx();
  zstd_d_ = ZSTD_createDCtx();
  if (LZ4F_isError(LZ4F_createCompressionContext(&lz4_c_, LZ4F_VERSION)) ||
      LZ4F_isError(LZ4F_createDecompressionContext(&lz4_d_, LZ4F_VERSION)) || !zstd_c_ || !zstd_d_) {
    this->~Codec();
    throw std::runtime_error("cannot create the zstd/lz4 contexts (out of memory)");
  }
}

Codec::~Codec() {
  ZSTD_freeCCtx(zstd_c_);
  ZSTD_freeDCtx(zstd_d_);
  LZ4F_freeCompressionContext(lz4_c_);
  LZ4F_freeDecompressionContext(lz4_d_);
  zstd_c_ = nullptr;
  zstd_d_ = nullptr;
  lz4_c_ = nullptr;
  lz4_d_ = nullptr;
}

void Codec::compress(Compression c, const std::uint8_t* in, std::size_t n, Bytes& out) {
  switch (c) {
    case Compression::kNone:
      out.assign(in, in + n);
      return;
    case Compression::kZstd: {
      out.resize(ZSTD_compressBound(n));
      const std::size_t size = ZSTD_compressCCtx(zstd_c_, out.data(), out.size(), in, n, kZstdLevel);
      if (ZSTD_isError(size)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(size));
      out.resize(size);
      return;
    }
    case Compression::kLz4: {
      LZ4F_preferences_t prefs{};
      prefs.frameInfo.contentSize = n;  // lets a reader check the size before it decompresses
      out.resize(LZ4F_compressFrameBound(n, &prefs));
      const auto check = [](std::size_t r) {
        if (LZ4F_isError(r)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(r));
        return r;
      };
      std::size_t size = check(LZ4F_compressBegin(lz4_c_, out.data(), out.size(), &prefs));
      size += check(LZ4F_compressUpdate(lz4_c_, out.data() + size, out.size() - size, in, n, nullptr));
      size += check(LZ4F_compressEnd(lz4_c_, out.data() + size, out.size() - size, nullptr));
      out.resize(size);
      return;
    }
  }
}

void Codec::decompress(Compression c, const std::uint8_t* in, std::size_t n, std::uint64_t uncompressed_size,
                       Bytes& out) {
  const auto wrongSize = [&](std::uint64_t got) {
    return std::runtime_error("decompresses to " + std::to_string(got) + " bytes, the chunk says " +
                              std::to_string(uncompressed_size));
  };
  switch (c) {
    case Compression::kNone:
      if (n != uncompressed_size) throw wrongSize(n);
      out.assign(in, in + n);
      return;
    case Compression::kZstd: {
      out.resize(uncompressed_size);
      const std::size_t size = ZSTD_decompressDCtx(zstd_d_, out.data(), out.size(), in, n);
      if (ZSTD_isError(size)) throw std::runtime_error(std::string("zstd data: ") + ZSTD_getErrorName(size));
      if (size != uncompressed_size) throw wrongSize(size);
      return;
    }
    case Compression::kLz4: {
      out.resize(uncompressed_size);
      LZ4F_resetDecompressionContext(lz4_d_);
      std::size_t done_in = 0, done_out = 0;
      while (done_in < n) {
        std::size_t in_size = n - done_in, out_size = out.size() - done_out;
        const std::size_t hint = LZ4F_decompress(lz4_d_, out.data() + done_out, &out_size, in + done_in, &in_size, nullptr);
        if (LZ4F_isError(hint)) throw std::runtime_error(std::string("lz4 data: ") + LZ4F_getErrorName(hint));
        done_in += in_size;
        done_out += out_size;
        if (hint == 0) break;  // the frame is complete
        if (in_size == 0 && out_size == 0) throw std::runtime_error("lz4 data: cut short, or larger than the chunk says");
      }
      if (done_out != uncompressed_size) throw wrongSize(done_out);
      return;
    }
  }
}

}  // namespace fcs::mcap::detail
