// The protocol's parsing of commands: every bad input of docs/protocol.md gets its code and a
// message that names what is wrong.
#include "server/protocol.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace huddle::server::protocol {
namespace {

Error error_of(std::string_view text) {
  const ParseResult result = parse_command(text);
  EXPECT_FALSE(result.command.has_value()) << text;
  return result.error;
}

TEST(ProtocolTest, ParsesEveryCommandIntoItsStruct) {
  auto auth = parse_command(R"({"type":"auth","token":"abc","id":3})");
  ASSERT_TRUE(auth.command);
  EXPECT_EQ(std::get<Auth>(auth.command->body).token, "abc");
  EXPECT_EQ(auth.command->id, 3.0);
  auto weights = parse_command(R"({"type":"set_weights","weights":{"Balanced":2,"Pressure":0.5}})");
  ASSERT_TRUE(weights.command);
  const auto& w = std::get<SetWeights>(weights.command->body).weights;
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(command_name(weights.command->body), "set_weights");
  EXPECT_TRUE(parse_command(R"({"type":"timeout"})").command);
  EXPECT_TRUE(parse_command(R"({"type":"resume"})").command);
  EXPECT_EQ(
      std::get<ForcePlay>(parse_command(R"({"type":"force_play","play":"X"})").command->body).play,
      "X");
  EXPECT_EQ(std::get<UploadPlaybook>(
                parse_command(R"({"type":"upload_playbook","source":"TEAM 4"})").command->body)
                .source,
            "TEAM 4");
  EXPECT_TRUE(std::get<FreezeWeights>(
                  parse_command(R"({"type":"freeze_weights","frozen":true})").command->body)
                  .frozen);
  const auto thaw = parse_command(R"({"type":"freeze_weights","frozen":false})");
  EXPECT_FALSE(std::get<FreezeWeights>(thaw.command->body).frozen);
  EXPECT_EQ(command_name(thaw.command->body), "freeze_weights");
  const auto reset = parse_command(R"({"type":"reset_weights"})");
  ASSERT_TRUE(reset.command);
  EXPECT_TRUE(std::holds_alternative<ResetWeights>(reset.command->body));
  EXPECT_EQ(command_name(reset.command->body), "reset_weights");
}

TEST(ProtocolTest, MalformedJsonAndNonObjectsAreBadJson) {
  EXPECT_EQ(error_of("{\"type\": ").code, "bad_json");
  EXPECT_EQ(error_of("[1, 2]").code, "bad_json");
  EXPECT_EQ(error_of("\"auth\"").code, "bad_json");
  EXPECT_EQ(error_of("").code, "bad_json");
  EXPECT_EQ(error_of("{\"type\":\"auth\",\"token\":\"\xff\"}").code, "bad_json");  // not UTF-8
}

TEST(ProtocolTest, MissingOrUnknownTypeIsUnknownType) {
  EXPECT_EQ(error_of(R"({"token":"x"})").code, "unknown_type");
  EXPECT_EQ(error_of(R"({"type":5})").code, "unknown_type");
  const Error unknown = error_of(R"({"type":"self_destruct"})");
  EXPECT_EQ(unknown.code, "unknown_type");
  EXPECT_NE(unknown.message.find("self_destruct"), std::string::npos);
}

TEST(ProtocolTest, MissingAndMistypedFieldsAreNamed) {
  const Error missing = error_of(R"({"type":"force_play"})");
  EXPECT_EQ(missing.code, "bad_field");
  EXPECT_NE(missing.message.find("`play`"), std::string::npos) << missing.message;
  const Error mistyped = error_of(R"({"type":"auth","token":42})");
  EXPECT_EQ(mistyped.code, "bad_field");
  EXPECT_NE(mistyped.message.find("`token`"), std::string::npos);
  EXPECT_NE(mistyped.message.find("a number"), std::string::npos) << mistyped.message;
  const Error weights = error_of(R"({"type":"set_weights","weights":[1,2]})");
  EXPECT_NE(weights.message.find("`weights`"), std::string::npos);
  const Error weight = error_of(R"({"type":"set_weights","weights":{"Balanced":"high"}})");
  EXPECT_NE(weight.message.find("`Balanced`"), std::string::npos) << weight.message;
  EXPECT_EQ(error_of(R"({"type":"upload_playbook"})").code, "bad_field");
  const Error no_frozen = error_of(R"({"type":"freeze_weights"})");
  EXPECT_EQ(no_frozen.code, "bad_field");
  EXPECT_NE(no_frozen.message.find("`frozen`"), std::string::npos) << no_frozen.message;
  EXPECT_NE(no_frozen.message.find("a boolean"), std::string::npos) << no_frozen.message;
  const Error frozen_text = error_of(R"({"type":"freeze_weights","frozen":"yes"})");
  EXPECT_EQ(frozen_text.code, "bad_field");
  EXPECT_NE(frozen_text.message.find("`frozen` must be a boolean, not a string"), std::string::npos)
      << frozen_text.message;
  EXPECT_NE(error_of(R"({"type":"freeze_weights","frozen":1})").message.find("not a number"),
            std::string::npos);
  const Error id = error_of(R"({"type":"timeout","id":"seven"})");
  EXPECT_NE(id.message.find("`id`"), std::string::npos);
}

TEST(ProtocolTest, TheIdIsKeptForTheErrorReply) {
  const ParseResult result = parse_command(R"({"type":"force_play","id":9})");
  EXPECT_FALSE(result.command);
  EXPECT_EQ(result.id, 9.0);
  const auto reply = nlohmann::json::parse(error(result.id, result.error));
  EXPECT_EQ(reply["type"], "error");
  EXPECT_EQ(reply["id"], 9);
  EXPECT_EQ(reply["code"], "bad_field");
}

TEST(ProtocolTest, ASpectatorMayOnlyAuthenticate) {
  EXPECT_EQ(allowed_commands({-1}, nullptr), std::vector<std::string>{"auth"});
  sim::match::CoachPermissions stoppage;
  stoppage.resume = true;
  stoppage.change_strategy = true;
  EXPECT_EQ(allowed_commands({-1}, &stoppage), std::vector<std::string>{"auth"});
  const std::vector<std::string> coach = allowed_commands({0}, &stoppage);
  EXPECT_EQ(coach, (std::vector<std::string>{"auth", "resume", "force_play", "set_weights",
                                             "upload_playbook"}));
  // A team whose playbook adapts may also freeze and reset its weights, when it may set them.
  EXPECT_EQ(allowed_commands({0}, &stoppage, true),
            (std::vector<std::string>{"auth", "resume", "force_play", "set_weights",
                                      "freeze_weights", "reset_weights", "upload_playbook"}));
  sim::match::CoachPermissions playing;
  playing.timeout = true;
  EXPECT_EQ(allowed_commands({0}, &playing, true), (std::vector<std::string>{"auth", "timeout"}));
  EXPECT_EQ(allowed_commands({-1}, &stoppage, true), std::vector<std::string>{"auth"});
}

TEST(ProtocolTest, ClipKeepsShortTextAndCutsLongTextAtACharacterBoundary) {
  EXPECT_EQ(clip("Pressure"), "Pressure");
  EXPECT_EQ(clip(std::string(64, 'a')), std::string(64, 'a'));
  EXPECT_EQ(clip(std::string(60000, 'Z')), std::string(64, 'Z') + "\u2026 (60000 bytes)");
  // 63 bytes, then a two-byte character across the limit: cut before it, not in it.
  const std::string text = std::string(63, 'a') + "\u00e9" + std::string(10, 'b');
  EXPECT_EQ(clip(text), std::string(63, 'a') + "\u2026 (75 bytes)");
  // The unknown command's name in an error is clipped too.
  const Error error = error_of(R"({"type":")" + std::string(5000, 'q') + R"("})");
  EXPECT_EQ(error.code, "unknown_type");
  EXPECT_LT(error.message.size(), 200u) << error.message.substr(0, 200);
  EXPECT_NE(error.message.find("(5000 bytes)"), std::string::npos) << error.message;
}

TEST(ProtocolTest, AnUploadResultKeepsAHundredDiagnosticsAndCountsTheRest) {
  nlohmann::json diagnostics;
  diagnostics["version"] = 1;
  diagnostics["diagnostics"] = nlohmann::json::array();
  for (int i = 0; i < 150; ++i) {
    diagnostics["diagnostics"].push_back({{"code", "PB205"},
                                          {"level", "error"},
                                          {"message", std::string(5000, 'n')},
                                          {"spans", nlohmann::json::array()},
                                          {"children", nlohmann::json::array()}});
  }
  diagnostics["errors"] = 150;
  const nlohmann::json result =
      nlohmann::json::parse(upload_result(4, false, diagnostics.dump(), "has errors"));
  EXPECT_EQ(result["diagnostics"]["diagnostics"].size(), kMaxDiagnostics);
  EXPECT_EQ(result["diagnostics"]["omitted"], 50);
  EXPECT_EQ(result["diagnostics"]["errors"], 150);
  EXPECT_LE(result["diagnostics"]["diagnostics"][0]["message"].get<std::string>().size(),
            kDiagnosticBytes + 32);
}

}  // namespace
}  // namespace huddle::server::protocol
