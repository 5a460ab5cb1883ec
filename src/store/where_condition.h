#pragma once
// `flow-curve --where COND`: the user's condition is pasted into `WHERE (...)` of a
// read-only statement on the `results` view (read_only_query.h bounds what it may do). It
// must be one expression: check_where_condition refuses what could end the statement or
// escape its parentheses, before it runs (docs/store.md).
#include <string>

namespace rheo {

// Outside string literals ('...', "...", `...`, [...], quotes doubled inside): no ';', no
// comments ('--', '/*'), parentheses balanced and never closing more than were opened, and
// not empty. Throws InputError("--where", where, ...) saying which rule it breaks.
void check_where_condition(const std::string& where);

}  // namespace rheo
