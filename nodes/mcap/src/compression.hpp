#pragma once
// Chunk compression with Debian's libzstd and liblz4 (LZ4 frame format, as MCAP's "lz4").
// The contexts live as long as the object, so compressing chunk after chunk allocates
// nothing once the output buffer has grown to the chunk size.
#include <cstdint>
#include <string>

#include "bytes.hpp"
#include "fcs/mcap/format.hpp"

struct ZSTD_CCtx_s;
struct ZSTD_DCtx_s;
struct LZ4F_cctx_s;
struct LZ4F_dctx_s;

namespace fcs::mcap::detail {

class Codec {
 public:
  Codec();
  ~Codec();
  Codec(const Codec&) = delete;
  Codec& operator=(const Codec&) = delete;

  /// Replaces `out` with `in` compressed (kNone: a copy). Throws std::runtime_error.
  void compress(Compression c, const std::uint8_t* in, std::size_t n, Bytes& out);
  /// Replaces `out` with the `uncompressed_size` bytes `in` decompresses to; throws
  /// std::runtime_error saying what is wrong (corrupt data, another size).
  void decompress(Compression c, const std::uint8_t* in, std::size_t n, std::uint64_t uncompressed_size, Bytes& out);

 private:
  ZSTD_CCtx_s* zstd_c_ = nullptr;
  ZSTD_DCtx_s* zstd_d_ = nullptr;
  LZ4F_cctx_s* lz4_c_ = nullptr;
  LZ4F_dctx_s* lz4_d_ = nullptr;
};

}  // namespace fcs::mcap::detail
