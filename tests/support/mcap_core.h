/// @file
/// The independent reader of Vireo's flight logs in a test: the MCAP project's own TypeScript
/// library (@mcap/core, on Node) reads a file indexed and streamed, checks its CRCs, indexes and
/// statistics, and validates every JSON message against its channel's JSON Schema (Ajv,
/// draft 2020-12). What it checks: tests/mcap_js/check.mjs and docs/log-format.md.
///
/// When Node or the checker's npm packages are missing the assertion fails, it never skips: an
/// independent check that quietly does not run looks exactly like one that passed. The message
/// says what to run (`./vireo setup`).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace vireo::test_support {

/// Success when `node tests/mcap_js/check.mjs file` exits 0; otherwise a failure carrying the
/// checker's output (which record, channel, message index and log time it rejects).
::testing::AssertionResult McapCoreAccepts(const std::filesystem::path& file);

/// Runs the checker on `file`: its exit status (-1 when it could not run) and what it printed
/// on stdout and stderr, interleaved.
struct McapCoreRun {
  int exit_code = -1;
  std::string output;
};
McapCoreRun RunMcapCore(const std::filesystem::path& file);

}  // namespace vireo::test_support
