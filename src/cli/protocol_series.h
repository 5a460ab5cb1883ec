#pragma once
// `series --point HASH` for a protocol point (docs/analysis.md, "Protocol figures"): the
// per-cycle moduli and Lissajous figures of an oscillation, the reversal summary and curve,
// the rate-step table; re-analysed from the stored series with analyse_protocol.
#include <string>

#include "analysis/protocol_analysis.h"
#include "cli/commands.h"
#include "store/stored_point.h"

namespace rheo::cli {

// Prints the report (and writes --plot); returns the exit status. --cycle must name a
// whole cycle of the series (InputError "--cycle" otherwise).
int protocol_series(const SeriesArgs& args, const StoredPoint& point, std::int64_t run_id,
                    const StressSeries& series, const analysis::ProtocolDescription& description,
                    const std::optional<StoredRunAverages>& stored);

}  // namespace rheo::cli
