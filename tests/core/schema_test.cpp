// The generic key schema (plnav/core/schema.hpp): one declaration read, written and documented.
#include <stdexcept>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "plnav/core/error.hpp"
#include "plnav/core/schema.hpp"

namespace plnav::schema {
namespace {

enum class Loss { kNone, kHuber };

double rad_of_deg(double x) {
  return x * 3.14159265358979323846 / 180.0;
}
double deg_of_rad(double x) {
  return x * 180.0 / 3.14159265358979323846;
}

struct Options {
  double interval_s = 1.0;
  double angle_rad = rad_of_deg(2.0);  // documented 2 deg, stored in rad
  int nodes = 10;
  bool fast = false;
  Loss loss = Loss::kNone;
  std::string order;  ///< which keys were read, in order (read_first first)
};

void options_schema(Visitor& v, Options& o, std::string_view nodes_doc = "window length") {
  v.section("solver", [&] {
    v.number("interval_s", o.interval_s, yaml::positive(10.0), "s", "node spacing");
    v.scaled("angle_deg", o.angle_rad, {rad_of_deg, deg_of_rad}, yaml::positive(180.0), "deg",
             "an angle stored in rad");
    v.integer("nodes", o.nodes, 2, 100, "", nodes_doc);
    v.boolean("fast", o.fast, "a flag");
    v.choice("loss", o.loss, {{"none", Loss::kNone}, {"huber", Loss::kHuber}}, "robust loss");
    v.custom("early", {"", "any text", "read before every other key",
                       [&o](const yaml::Reader&, const YAML::Node&, const YAML::Node&) {
                         o.order += "early ";
                       },
                       [] { return std::optional<YAML::Node>(); }, "off", true});
  });
}

Options read(const std::string& text) {
  Options o;
  YamlRead r(YAML::Load(text), "o.yaml");
  r.run([&o](Visitor& v) { options_schema(v, o); });
  return o;
}

TEST(Schema, ReadsWritesAndParsesBack) {
  const Options o = read("solver:\n  nodes: 7\n  angle_deg: 3.3\n  loss: huber\n  early: x\n");
  EXPECT_EQ(o.nodes, 7);
  EXPECT_EQ(o.angle_rad, rad_of_deg(3.3));
  EXPECT_EQ(o.loss, Loss::kHuber);
  EXPECT_EQ(o.order, "early ");
  Options copy = o;
  YamlWrite w;
  options_schema(w, copy);
  const std::string text = w.str();
  // The stored rad prints as the documented 3.3 deg, not 3.3000000000000003.
  EXPECT_NE(text.find("angle_deg: 3.3\n"), std::string::npos) << text;
  const Options back = read(text);
  EXPECT_EQ(back.angle_rad, o.angle_rad);
  EXPECT_EQ(back.nodes, 7);
  EXPECT_EQ(back.loss, Loss::kHuber);
}

TEST(Schema, UnknownKeysAndBadValuesNameFileLineAndPath) {
  try {
    read("solver:\n  nodes: 7\n  nodez: 3\n");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "o.yaml:3: unknown key 'nodez' in solver (allowed: interval_s, angle_deg, nodes, "
              "fast, loss, early)");
  }
  try {
    read("solver:\n  interval_s: 11\n");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "o.yaml:2: solver.interval_s: must be > 0 and <= 10 s, got 11");
  }
  EXPECT_THROW(read("solvr: {}\n"), InputError);
}

TEST(Schema, CatalogueRefusesAKeyWithoutADocLine) {
  Options o;
  Catalogue ok;
  options_schema(ok, o);
  ASSERT_EQ(ok.rows().size(), 6u);
  EXPECT_EQ(ok.rows()[1].path, "solver.angle_deg");
  EXPECT_EQ(ok.rows()[1].default_text, "2");  // the documented unit, the shortest text
  EXPECT_EQ(ok.markdown([](const std::string&) { return true; }).substr(0, 45),
            "| key | unit | default | range | meaning |\n|-");
  Catalogue missing;
  EXPECT_THROW(options_schema(missing, o, ""), std::logic_error);
}

TEST(Schema, GeneratedPartsOfADocument) {
  const std::string doc = "a\n<!-- BEGIN GENERATED t -->\nold\n<!-- END GENERATED t -->\nb\n";
  EXPECT_EQ(generated_part(doc, "t"), "old\n");
  EXPECT_EQ(replace_generated(doc, "t", "new\n"),
            "a\n<!-- BEGIN GENERATED t -->\nnew\n<!-- END GENERATED t -->\nb\n");
  EXPECT_THROW(generated_part(doc, "u"), std::runtime_error);
}

}  // namespace
}  // namespace plnav::schema
