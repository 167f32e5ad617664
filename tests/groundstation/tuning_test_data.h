// The shipped pan controller for the tuner's widget tests, read as the ground station reads it.
#pragma once

#include <gtest/gtest.h>

#include <QStringList>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fuzzy/definition.h"
#include "fuzzy_io/formats.h"

namespace vireo::gstuning {

inline fuzzy::Definition pan() {
  std::ifstream in(std::filesystem::path(VIREO_CONTROLLERS_DIR) / "pan.json");
  std::stringstream text;
  text << in.rdbuf();
  auto r = fuzzy_io::from_json(text.str());
  EXPECT_TRUE(r.ok());
  return r.ok() ? *r : fuzzy::Definition{};
}

/// The default names of seven terms, which pan's variables use.
inline const QStringList kSeven = {"NB", "NM", "NS", "ZE", "PS", "PM", "PB"};

}  // namespace vireo::gstuning
