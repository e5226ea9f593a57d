#pragma once
/// @file docs_table.hpp
/// The one check that a docs key table is the schema's: the text between the
/// `<!-- BEGIN GENERATED <marker> -->` / `END` markers of docs/<doc> must equal the table a
/// schema generates. With PLNAV_UPDATE_DOCS=1 the part is first rewritten from the schema
/// (scripts/update-docs-keys.sh runs the tests that way).

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "common/text_file.hpp"
#include "plnav/core/schema.hpp"

namespace plnav::test {

inline void expect_docs_table(const std::string& doc, const std::string& marker,
                              const std::string& table) {
  const std::string path = (std::filesystem::path(PLNAV_SOURCE_DIR) / "docs" / doc).string();
  std::string text = read_file(path);
  ASSERT_FALSE(text.empty()) << path;
  if (const char* u = std::getenv("PLNAV_UPDATE_DOCS"); u && std::string(u) == "1") {
    text = schema::replace_generated(text, marker, table);
    std::ofstream(path) << text;
  }
  EXPECT_EQ(schema::generated_part(text, marker), table)
      << "docs/" << doc << "'s '" << marker
      << "' table is not the schema's: run scripts/update-docs-keys.sh";
}

}  // namespace plnav::test
