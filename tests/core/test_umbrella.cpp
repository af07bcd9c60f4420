// The umbrella header lists every public header (everything under include/vkc/ outside detail/ folders).
// That it compiles on its own is checked by the downstream project (tests/downstream/main.cpp), which includes it
// from the installed package: including it here too would cost every test build the whole library's parse.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

TEST_CASE("vkc/vkc.hpp includes every public header", "[core][umbrella]") {
  namespace fs = std::filesystem;
  const fs::path include_dir = fs::path(VKC_MODELS_DIR).parent_path() / "include";
  std::ifstream in(include_dir / "vkc" / "vkc.hpp");
  REQUIRE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string umbrella = ss.str();
  int headers = 0;
  for (const auto& entry : fs::recursive_directory_iterator(include_dir / "vkc")) {
    if (!entry.is_regular_file() || entry.path().extension() != ".hpp") continue;
    const std::string rel = fs::relative(entry.path(), include_dir).generic_string();
    if (rel == "vkc/vkc.hpp" || rel.find("/detail/") != std::string::npos) continue;
    ++headers;
    CAPTURE(rel);
    CHECK(umbrella.find("#include \"" + rel + "\"") != std::string::npos);
  }
  REQUIRE(headers >= 5);
}
