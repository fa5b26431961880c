// Plugin loading failure modes, each with its own deliberately bad plugin:
// every one is refused with a clear message and the process keeps running.
#include <gtest/gtest.h>

#include <astromic/aero_model.hpp>

#include "loader/builtin_plugins.hpp"
#include "loader/plugin_registry.hpp"

namespace fs = std::filesystem;
using astromic::PluginKind;
using astromic::plugins::PluginError;
using astromic::plugins::PluginRegistry;

namespace {

fs::path bad(const std::string& name) { return fs::path(ASTROMIC_BAD_PLUGIN_DIR) / (name + ".so"); }

TEST(Loader, LibraryWithoutEntryIsRefused) {
  PluginRegistry registry;
  const std::string reason = registry.load_library(bad("missing_entry"));
  EXPECT_NE(reason.find("not an astromic plugin"), std::string::npos) << reason;
  EXPECT_NE(reason.find("astromic_plugin_abi"), std::string::npos) << reason;
  EXPECT_TRUE(registry.list().empty());
}

TEST(Loader, AbiMismatchIsRefusedSayingWhatDiffers) {
  PluginRegistry registry;
  const std::string reason = registry.load_library(bad("abi_mismatch"));
  EXPECT_NE(reason.find("ABI mismatch"), std::string::npos) << reason;
  EXPECT_NE(reason.find("999"), std::string::npos) << reason;
  EXPECT_EQ(registry.find("abi_mismatch"), nullptr);
}

TEST(Loader, HandshakeComparesAlignmentAndCompiler) {
  astromic::PluginAbi plugin = astromic::current_abi();
  const astromic::PluginAbi host = astromic::current_abi();
  EXPECT_EQ(astromic::plugins::compare_abi(plugin, host), "");
  plugin.eigen_max_align_bytes = host.eigen_max_align_bytes == 16 ? 32 : 16;
  EXPECT_NE(astromic::plugins::compare_abi(plugin, host).find("EIGEN_MAX_ALIGN_BYTES"),
            std::string::npos);
  plugin = host;
  std::snprintf(plugin.compiler, sizeof(plugin.compiler), "clang 99");
  EXPECT_NE(astromic::plugins::compare_abi(plugin, host).find("clang 99"), std::string::npos);
}

TEST(Loader, WrongKindIsRefusedAtSelection) {
  PluginRegistry registry;
  ASSERT_EQ(registry.load_library(bad("wrong_kind")), "");
  try {
    registry.require("wrong_kind", PluginKind::aero_model);
    FAIL() << "a solver must not be accepted as an aero model";
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("is a solver, not a aero_model"), std::string::npos)
        << e.what();
  }
}

TEST(Loader, ThrowingFactoryIsReportedAndTheProcessGoesOn) {
  PluginRegistry registry;
  ASSERT_EQ(registry.load_library(bad("throwing_factory")), "");
  const auto& record = registry.require("throwing_factory", PluginKind::aero_model);
  try {
    registry.create(record, {});
    FAIL() << "the factory throws";
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("deliberate failure in the factory"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("throwing_factory"), std::string::npos);
  }
  // The registry still works afterwards.
  for (const auto* entry : astromic::plugins::builtin_plugin_entries())
    registry.add_builtin(*entry);
  EXPECT_NE(registry.find("theodorsen"), nullptr);
}

TEST(Loader, UnknownNameListsFoldersAndPlugins) {
  PluginRegistry registry;
  registry.scan_directory(ASTROMIC_BAD_PLUGIN_DIR);
  try {
    registry.require("no_such_model", PluginKind::aero_model);
    FAIL();
  } catch (const PluginError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(ASTROMIC_BAD_PLUGIN_DIR), std::string::npos) << message;
    EXPECT_NE(message.find("throwing_factory"), std::string::npos) << message;
    EXPECT_NE(message.find("refused"), std::string::npos) << message;
  }
}

TEST(Loader, ObjectKeepsItsLibraryLoaded) {
  std::shared_ptr<astromic::AeroModel> model;
  {
    PluginRegistry registry;
    registry.scan_directory(fs::path(ASTROMIC_CLI).parent_path().parent_path() / "plugins");
    const auto& record = registry.require("theodorsen", PluginKind::aero_model);
    ASSERT_NE(record.file, "built-in");
    EXPECT_EQ(record.sha256.size(), 64u);
    model = registry.create_as<astromic::AeroModel>(record, [&] {
      astromic::ParameterSet p;
      for (const auto& spec : record.descriptor.parameters) {
        if (spec.default_value) p.set(spec.name, *spec.default_value);
      }
      return p;
    }());
  }  // the registry (and its handles) are gone; the object must still work
  astromic::AeroCase c;
  c.reduced_frequency = 0.5;
  const auto coefficients = model->coefficients(c);
  // l_hh = 1 - 2 i C(k) / k with C(0.5) = 0.5979 - 0.1507 i (Theodorsen's tables).
  EXPECT_NEAR(coefficients.l_hh.real(), 1.0 + 2.0 * (-0.1507) / 0.5, 2e-3);
  EXPECT_NEAR(coefficients.l_hh.imag(), -2.0 * 0.5979 / 0.5, 2e-3);
  model.reset();
}

}  // namespace
