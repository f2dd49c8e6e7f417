// The match records' JSON (records.h; docs/log.md is the contract): the same code writes a
// record to the log and to the WebSocket. The log's reader (match_log.h) reads them back.
#pragma once

#include "sim/match/json_writer.h"
#include "sim/match/records.h"

namespace huddle::sim::match {

// The record's members, written into the object `out` has open: a caller that adds members of
// its own (the protocol's `seq` and `sent_at`) writes the braces and its members around them.
void write_members(JsonWriter& out, const StateRecord& record);
void write_members(JsonWriter& out, const EventRecord& record);  // "t", "event", its fields

// The record as the log's line holds it: {"type":"state", …} or {"type":"event", …}.
void write_record(JsonWriter& out, const StateRecord& record);
void write_record(JsonWriter& out, const EventRecord& record);

}  // namespace huddle::sim::match
