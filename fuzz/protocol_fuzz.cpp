// libFuzzer target: any bytes as one WebSocket text frame through the command parser, and its
// answer serialised as the session would send it (docs/protocol.md). Every frame a client sends
// reaches parse_command before any check of who sent it, so it must never crash, throw, leak or
// answer with something that is not a JSON object. Besides the sanitizers' findings, the checks
// below abort on what a client would notice: a refusal without a code the protocol documents, an
// id that is not echoed, an answer the parser itself does not read back as a JSON object.
// Run it with `scripts/fuzz.sh protocol_fuzz`.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>

#include "server/protocol.h"

namespace {

namespace protocol = huddle::server::protocol;

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "protocol_fuzz: invariant violated: %s\n", what);
  std::abort();
}

// The codes parse_command may refuse with (the others are the match's, given later).
constexpr std::array<std::string_view, 3> kParseCodes = {"bad_json", "unknown_type", "bad_field"};

// A message the server sends is a JSON object that carries the id it answers: the parser reads it
// back as an object (never bad_json) and finds the same id. No message is a command.
void check_sendable(const std::string& message, std::optional<double> id) {
  if (message.empty() || message.front() != '{' || message.back() != '}') {
    fail("an answer that is not a JSON object");
  }
  const protocol::ParseResult reread = protocol::parse_command(message);
  if (reread.command) fail("an answer that is a command");
  if (reread.error.code == "bad_json") fail("an answer that is not JSON");
  if (id && reread.id != id) fail("an answer that does not echo the command's id");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const protocol::ParseResult parsed = protocol::parse_command(text);
  if (parsed.command) {
    if (!parsed.error.code.empty()) fail("a command and an error at once");
    if (parsed.command->id != parsed.id) fail("the command's id is not the result's");
    const std::string_view name = protocol::command_name(parsed.command->body);
    if (name.empty()) fail("a command without a name");
    check_sendable(protocol::ack(parsed.command->id, name), parsed.id);
    return 0;
  }
  if (std::find(kParseCodes.begin(), kParseCodes.end(), parsed.error.code) == kParseCodes.end()) {
    fail("a refusal with a code docs/protocol.md does not list for parsing");
  }
  if (parsed.error.message.empty()) fail("a refusal without a message");
  check_sendable(protocol::error(parsed.id, parsed.error), parsed.id);
  return 0;
}
