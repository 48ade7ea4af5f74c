// runs.csv of the "monte_carlo" experiment (monte_carlo_internal.hpp): one row per (run, case),
// each number as its shortest round-trip decimal, so that a merge reads back exactly the table
// that one process computes (cmglab/io/csv.hpp).
#include "cmglab/io/csv.hpp"
#include "monte_carlo_internal.hpp"
#include "output.hpp"

namespace cmglab::mc::internal {

std::vector<std::string> RunsHeader(const Settings& s) {
  std::vector<std::string> h = {"run",
                                "case",
                                "max_torque_error",
                                "rms_torque_error",
                                "min_sigma3",
                                "max_rate_norm",
                                "max_condition_number",
                                "condition_exceeded",
                                "fallback_steps",
                                "b_indefinite_steps",
                                "infinite_steps",
                                "start_condition_number",
                                "rejected_draws"};
  for (int i = 1; i <= s.array.size(); ++i) h.push_back("gamma0_" + std::to_string(i));
  return h;
}

std::string RunsCsv(const Settings& s, const Table& t, const std::vector<long>& runs) {
  CsvWriter csv(RunsHeader(s));
  for (long r : runs) {
    const RunStart& st = t.starts[r];
    for (size_t c = 0; c < t.cases; ++c) {
      const RunRecord& x = t.At(c, r);
      std::vector<std::string> cells = {std::to_string(r),
                                        s.cases[c].first,
                                        FormatNumber(x.max_torque_error),
                                        FormatNumber(x.rms_torque_error),
                                        FormatNumber(x.min_sigma3),
                                        FormatNumber(x.max_rate_norm),
                                        FormatNumber(x.max_condition_number),
                                        std::to_string(x.condition_exceeded),
                                        std::to_string(x.fallback_steps),
                                        std::to_string(x.b_indefinite_steps),
                                        std::to_string(x.infinite_steps),
                                        FormatNumber(st.condition_number),
                                        std::to_string(st.rejected_draws)};
      for (int i = 0; i < st.gamma0.size(); ++i) cells.push_back(FormatNumber(st.gamma0[i]));
      csv.RowMixed(cells);
    }
  }
  return csv.text();
}

void ParseRuns(const std::string& text, const std::string& where, const Settings& s,
               const std::function<bool(long)>& allowed, Table* t, std::vector<char>* seen) {
  const CsvTable csv = ParseCsvTable(text, where);
  if (!csv.ok || csv.header != RunsHeader(s))
    throw CsvError(where + ":1: not the runs.csv header this experiment writes");
  const int n = s.array.size();
  std::vector<char> start_seen(s.runs, 0);
  for (size_t row = 0; row < csv.rows.size(); ++row) {
    const std::vector<std::string>& cells = csv.rows[row];
    auto fail = [&](const std::string& what) { csv.Fail(row, std::string::npos, what); };
    auto number = [&](size_t c) { return csv.NumberAt(row, c); };
    auto integer = [&](size_t c) { return csv.IntegerAt(row, c); };
    const long r = integer(0);
    if (r < 0 || r >= s.runs)
      fail("run " + cells[0] + " outside [0, " + std::to_string(s.runs) + ")");
    if (!allowed(r)) fail("run " + cells[0] + " does not belong to this shard");
    size_t c = 0;
    while (c < s.cases.size() && s.cases[c].first != cells[1]) ++c;
    if (c == s.cases.size()) fail("case '" + cells[1] + "' is not in the experiment file");
    char& mark = (*seen)[c * s.runs + r];
    if (mark) fail("run " + cells[0] + " of case '" + cells[1] + "' appears twice");
    mark = 1;
    RunRecord& x = t->At(c, r);
    x.max_torque_error = number(2);
    x.rms_torque_error = number(3);
    x.min_sigma3 = number(4);
    x.max_rate_norm = number(5);
    x.max_condition_number = number(6);
    x.condition_exceeded = integer(7);
    x.fallback_steps = integer(8);
    x.b_indefinite_steps = integer(9);
    x.infinite_steps = integer(10);
    RunStart st;
    st.condition_number = number(11);
    st.rejected_draws = integer(12);
    st.gamma0.resize(n);
    for (int i = 0; i < n; ++i) st.gamma0[i] = number(13 + i);
    if (!start_seen[r]) {
      t->starts[r] = st;
      start_seen[r] = 1;
    } else if (!(t->starts[r].gamma0 == st.gamma0) ||
               t->starts[r].condition_number != st.condition_number ||
               t->starts[r].rejected_draws != st.rejected_draws) {
      fail("run " + cells[0] + ": the start differs from the run's earlier rows");
    }
  }
}

void CheckComplete(const Settings& s, const std::vector<char>& seen, const std::string& what) {
  for (long r = 0; r < s.runs; ++r)
    for (size_t c = 0; c < s.cases.size(); ++c)
      if (!seen[c * s.runs + r])
        throw std::invalid_argument(what + ": run " + std::to_string(r) + " of case '" +
                                    s.cases[c].first + "' is missing");
}

}  // namespace cmglab::mc::internal
