#include "recorder/log_records.h"

#include <algorithm>

namespace vireo::recorder {
namespace {

constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

int sextet(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

}  // namespace

bool is_event_kind(std::string_view kind) {
  return std::find(kEventKinds.begin(), kEventKinds.end(), kind) != kEventKinds.end();
}

nlohmann::ordered_json compressed_image_schema() {
  using J = nlohmann::ordered_json;
  J time = {{"type", "object"},
            {"title", "time"},
            {"description", "log time of the image"},
            {"properties",
             {{"sec", {{"type", "integer"}, {"minimum", 0}}},
              {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}},
            {"required", {"sec", "nsec"}}};
  return {
      {"$schema", "https://json-schema.org/draft/2020-12/schema"},
      {"title", kCompressedImageSchema},
      {"description", "an encoded image (a thumbnail of one camera)"},
      {"type", "object"},
      {"properties",
       {{"timestamp", time},
        {"frame_id", {{"type", "string"}, {"description", "the camera"}}},
        {"data",
         {{"type", "string"}, {"contentEncoding", "base64"}, {"description", "the encoded image"}}},
        {"format", {{"type", "string"}, {"description", "jpeg, png or webp"}}}}},
      {"required", {"timestamp", "frame_id", "data", "format"}}};
}

nlohmann::ordered_json to_json(const CompressedImage& image, std::int64_t timestamp_ns) {
  const std::int64_t sec = timestamp_ns / 1'000'000'000;
  const std::int64_t nsec = timestamp_ns % 1'000'000'000;
  nlohmann::ordered_json j;
  j["timestamp"] = {{"sec", sec}, {"nsec", nsec}};
  j["frame_id"] = image.frame_id;
  j["data"] = base64_encode(image.data);
  j["format"] = image.format;
  return j;
}

std::string base64_encode(const std::vector<std::uint8_t>& bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const std::uint32_t n = bytes[i] << 16 | bytes[i + 1] << 8 | bytes[i + 2];
    out += kAlphabet[n >> 18 & 63];
    out += kAlphabet[n >> 12 & 63];
    out += kAlphabet[n >> 6 & 63];
    out += kAlphabet[n & 63];
  }
  if (const std::size_t rest = bytes.size() - i; rest > 0) {
    const std::uint32_t n = bytes[i] << 16 | (rest == 2 ? bytes[i + 1] << 8 : 0);
    out += kAlphabet[n >> 18 & 63];
    out += kAlphabet[n >> 12 & 63];
    out += rest == 2 ? kAlphabet[n >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

bool base64_decode(std::string_view text, std::vector<std::uint8_t>& bytes) {
  bytes.clear();
  if (text.size() % 4 != 0) return false;
  bytes.reserve(text.size() / 4 * 3);
  for (std::size_t i = 0; i < text.size(); i += 4) {
    const bool last = i + 4 == text.size();
    const int pad = last ? (text[i + 3] == '=') + (text[i + 2] == '=') : 0;
    if (pad == 1 && text[i + 2] == '=') return false;  // "x=y=" is not padding
    std::uint32_t n = 0;
    for (int k = 0; k < 4 - pad; ++k) {
      const int s = sextet(text[i + k]);
      if (s < 0) return false;
      n |= static_cast<std::uint32_t>(s) << (18 - 6 * k);
    }
    bytes.push_back(static_cast<std::uint8_t>(n >> 16));
    if (pad < 2) bytes.push_back(static_cast<std::uint8_t>(n >> 8 & 0xff));
    if (pad < 1) bytes.push_back(static_cast<std::uint8_t>(n & 0xff));
  }
  return true;
}

}  // namespace vireo::recorder
