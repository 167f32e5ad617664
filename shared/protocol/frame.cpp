#include "protocol/frame.h"

#include <cassert>
#include <cstring>

namespace vireo::protocol {
namespace {

constexpr std::uint8_t kMagic0 = 'V';
constexpr std::uint8_t kMagic1 = 'R';

template <class T>
void store(std::uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof(T));
}
template <class T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

}  // namespace

void seal(const Header& h, std::span<const std::uint8_t> payload, const Authenticator& auth,
          std::vector<std::uint8_t>& out) {
  assert(payload.size() <= kMaxPayloadBytes);
  out.resize(kHeaderBytes + payload.size() + kTagBytes);
  std::uint8_t* p = out.data();
  p[0] = kMagic0;
  p[1] = kMagic1;
  p[2] = kProtocolVersion;
  p[3] = static_cast<std::uint8_t>(h.type);
  store<std::uint16_t>(p + 4, h.vehicle_id);
  p[6] = static_cast<std::uint8_t>(h.sender);
  p[7] = 0;
  store<std::uint16_t>(p + 8, static_cast<std::uint16_t>(payload.size()));
  store<std::uint32_t>(p + 10, h.session_id);
  store<std::uint32_t>(p + 14, h.seq);
  store<std::int64_t>(p + 18, h.send_time_ns);
  if (!payload.empty()) std::memcpy(p + kHeaderBytes, payload.data(), payload.size());
  const std::size_t body = kHeaderBytes + payload.size();
  const Tag t = auth.tag({p, body});
  std::memcpy(p + body, t.data(), t.size());
}

base::Result<Opened, DropReason> open(std::span<const std::uint8_t> d, const Authenticator& auth) {
  if (d.size() > kMaxDatagramBytes) return DropReason::too_large;
  if (d.size() < kHeaderBytes + kTagBytes) return DropReason::too_short;
  const std::uint8_t* p = d.data();
  if (p[0] != kMagic0 || p[1] != kMagic1) return DropReason::bad_magic;
  if (p[2] != kProtocolVersion) return DropReason::bad_version;
  const auto len = load<std::uint16_t>(p + 8);
  if (kHeaderBytes + len + kTagBytes != d.size() || p[7] != 0) return DropReason::bad_length;
  const std::size_t body = kHeaderBytes + len;
  // Nothing in the header is trusted (not even the sender role) until the tag checks out.
  if (!auth.verify(d.first(body), {}, d.subspan(body, kTagBytes))) return DropReason::bad_tag;
  Opened o;
  o.header.type = static_cast<MessageType>(p[3]);
  o.header.vehicle_id = load<std::uint16_t>(p + 4);
  o.header.sender = static_cast<Role>(p[6]);
  o.header.session_id = load<std::uint32_t>(p + 10);
  o.header.seq = load<std::uint32_t>(p + 14);
  o.header.send_time_ns = load<std::int64_t>(p + 18);
  if (!is_known(o.header.sender)) return DropReason::malformed_payload;
  o.payload = d.subspan(kHeaderBytes, len);
  return o;
}

void seal_message(Header h, const Message& m, const Authenticator& auth,
                  std::vector<std::uint8_t>& out, std::vector<std::uint8_t>& scratch) {
  scratch.clear();
  encode_payload(m, scratch);
  h.type = type_of(m);
  seal(h, scratch, auth, out);
}

}  // namespace vireo::protocol
