/// @file
/// Controller files: Vireo's JSON (the native format, with a schema version), fuzzylite's FLL and
/// MATLAB's FIS. Readers report every problem they find by field; a file that uses a feature
/// Vireo lacks is refused with an `unsupported_feature` problem naming it, never silently changed.
/// Where a format means something slightly different from Vireo without changing results inside
/// the ranges (fuzzylite's unlocked input ranges, the FLL resolution Vireo does not need), the
/// difference comes back as a note, to be shown to the user.
///
/// What a format has no place for (units, the definition's version, layouts: expanded into
/// terms) is dropped on export with a note saying so.
///
/// Readers check the structure; the meaning (ranges, parameters, rules) is checked by
/// fuzzy::validate(), which Controller::compile() runs.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzy/definition.h"
#include "fuzzy/problem.h"

namespace vireo::fuzzy_io {

using fuzzy::Definition;
using fuzzy::Problem;
using fuzzy::ProblemCode;
using fuzzy::Problems;
using fuzzy::Result;

/// A definition read from a file, and what the user should know about the translation.
struct Imported {
  Definition definition;
  std::vector<std::string> notes;
};

/// A definition written for another tool, and what the user should know about it.
struct Exported {
  std::string text;
  std::vector<std::string> notes;
};

// ---- Vireo JSON (docs/fuzzy.md "File format") --------------------------------------------------

/// Reads a JSON controller; refuses a schema_version newer than fuzzy::kSchemaVersion.
Result<Definition> from_json(std::string_view text);
/// Writes one: stable key order, one rule or table row per line, numbers that read back exactly.
/// Precondition: every string is valid UTF-8, as every reader here guarantees (nlohmann::json
/// throws otherwise).
std::string to_json(const Definition& definition);

// ---- fuzzylite FLL
// --------------------------------------------------------------------------------

struct FllOptions {
  /// The resolution written for fuzzylite's integral defuzzifiers (Vireo integrates exactly).
  int resolution = 100;
};
Result<Imported> from_fll(std::string_view text);
Result<Exported> to_fll(const Definition& definition, const FllOptions& options = {});

// ---- MATLAB FIS
// -----------------------------------------------------------------------------------

Result<Imported> from_fis(std::string_view text);
Result<Exported> to_fis(const Definition& definition);

// ---- Files
// ------------------------------------------------------------------------------------------

enum class Format { json, fll, fis };
/// By extension: .json, .fll, .fis (case-insensitive).
std::optional<Format> format_of(const std::filesystem::path& path);

/// The largest controller file read_file() reads: four times what the agent takes over the link
/// (256 KiB), and more than the engine's largest controller (512 rules of up to 64 nodes, 16
/// inputs and 8 outputs of 32 terms) needs with names of the usual length.
inline constexpr std::size_t kMaxFileBytes = std::size_t{1} << 20;

/// Reads a file in the format its extension names. Problems name the file in their field. A
/// file larger than kMaxFileBytes is refused (limit_exceeded) after reading kMaxFileBytes + 1.
Result<Imported> read_file(const std::filesystem::path& path);
/// The text of a definition in a format.
Result<Exported> write_text(const Definition& definition, Format format,
                            const FllOptions& options = {});
/// Writes a file in the format its extension names; the notes of the translation come back.
Result<std::vector<std::string>> write_file(const Definition& definition,
                                            const std::filesystem::path& path,
                                            const FllOptions& options = {});

}  // namespace vireo::fuzzy_io
