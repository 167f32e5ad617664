#include "control/controller_set.h"

#include <openssl/evp.h>

#include <algorithm>
#include <cassert>

#include "fuzzy_io/formats.h"

namespace vireo::control {
namespace {

std::string join(std::string_view slot, const fuzzy::Problems& problems) {
  std::string out;
  for (const fuzzy::Problem& p : problems) {
    if (!out.empty()) out += "; ";
    out += std::string(slot) + ": " + fuzzy::to_string(p);
  }
  return out;
}

}  // namespace

Sha256 sha256(std::string_view bytes) {
  Sha256 digest{};
  unsigned int n = 0;
  EVP_Digest(bytes.data(), bytes.size(), digest.data(), &n, EVP_sha256(), nullptr);
  assert(n == digest.size());
  return digest;
}

std::string hex(const Sha256& digest, std::size_t n) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < std::min(n, digest.size()); ++i) {
    out += kDigits[digest[i] >> 4];
    out += kDigits[digest[i] & 15];
  }
  return out;
}

base::Result<std::unique_ptr<ControllerSet>, std::string> ControllerSet::create(
    const std::map<std::string, std::string>& json_by_slot,
    const std::map<std::string, std::string>& origin_by_slot) {
  std::unique_ptr<ControllerSet> set(new ControllerSet);
  std::string errors;
  auto fail = [&](const std::string& text) { errors += (errors.empty() ? "" : "; ") + text; };
  for (std::string_view name : kSlotNames) {
    const std::string slot(name);
    auto origin = origin_by_slot.find(slot);
    const std::string where = origin == origin_by_slot.end() ? slot : origin->second;
    auto text = json_by_slot.find(slot);
    if (text == json_by_slot.end()) {
      fail(where + ": no controller given");
      continue;
    }
    auto definition = fuzzy_io::from_json(text->second);
    if (!definition) {
      fail(join(where, definition.problems()));
      continue;
    }
    auto controller = fuzzy::Controller::compile(std::move(*definition));
    if (!controller) {
      fail(join(where, controller.problems()));
      continue;
    }
    Entry e;
    const std::uint64_t version = controller->version();
    e.running_sha = sha256(text->second);
    e.sha_by_version[version] = e.running_sha;
    e.file_by_version[version] = text->second;
    e.slot = std::make_unique<fuzzy::ControllerSlot>(std::move(*controller));
    set->entries_.emplace(slot, std::move(e));
  }
  if (!errors.empty()) return errors;
  return set;
}

ControllerSet::Entry* ControllerSet::find(std::string_view slot) {
  auto it = entries_.find(slot);
  return it == entries_.end() ? nullptr : &it->second;
}

const ControllerSet::Entry* ControllerSet::find(std::string_view slot) const {
  auto it = entries_.find(slot);
  return it == entries_.end() ? nullptr : &it->second;
}

fuzzy::ControllerSlot::Snapshot ControllerSet::snapshot(std::string_view slot) const {
  const Entry* e = find(slot);
  assert(e);
  return e->slot->current();
}

base::Result<std::uint64_t, std::string> ControllerSet::install(std::string_view slot,
                                                                std::string_view json) {
  Entry* e = find(slot);
  if (!e) return "unknown slot '" + std::string(slot) + "' (pan, tilt or heading)";
  auto definition = fuzzy_io::from_json(json);
  if (!definition) return join(slot, definition.problems());
  std::lock_guard serial(install_);
  auto version = e->slot->install(std::move(*definition));
  if (!version) return join(slot, version.problems());
  std::lock_guard lock(mutex_);
  e->running_sha = sha256(json);
  e->sha_by_version[*version] = e->running_sha;
  e->file_by_version[*version] = std::string(json);
  // Only the versions the slot can still run again keep their file.
  const auto held = e->slot->history();
  std::erase_if(e->file_by_version, [&](const auto& kv) {
    return kv.first != *version && std::find(held.begin(), held.end(), kv.first) == held.end();
  });
  return *version;
}

base::Result<std::uint64_t, std::string> ControllerSet::rollback(std::string_view slot,
                                                                 std::uint64_t version) {
  Entry* e = find(slot);
  if (!e) return "unknown slot '" + std::string(slot) + "' (pan, tilt or heading)";
  std::lock_guard serial(install_);
  auto running = e->slot->rollback(version);
  if (!running) return join(slot, running.problems());
  std::lock_guard lock(mutex_);
  e->running_sha = e->sha_by_version[*running];
  return *running;
}

std::optional<std::string> ControllerSet::file(std::string_view slot, std::uint64_t version) const {
  const Entry* e = find(slot);
  if (!e) return std::nullopt;
  std::lock_guard lock(mutex_);
  auto it = e->file_by_version.find(version);
  if (it == e->file_by_version.end()) return std::nullopt;
  return it->second;
}

std::vector<SlotStatus> ControllerSet::status() const {
  std::vector<SlotStatus> out;
  for (std::string_view name : kSlotNames) {
    const Entry* e = find(name);
    SlotStatus s;
    s.slot = std::string(name);
    s.version = e->slot->current()->version();
    s.history = e->slot->history();
    std::lock_guard lock(mutex_);
    s.sha256 = e->running_sha;
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace vireo::control
