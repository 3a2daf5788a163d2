// framework/plot/signal_plot.*: the time window, the sparing event markers and the names
// suggested for a signal the file does not have, on results made up here.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>

#include "framework/error.h"
#include "framework/plot/signal_plot.h"

namespace rigflow::plot {
namespace signal_plot_test {

// x = 0, 0.01, ..., 4 (exact quotients, so 1 and 3 are rows); theta.out = x, plant.theta = -x.
ResultData known_data() {
  ResultData data;
  data.path = "known.csv";
  data.labels = {"theta.out[0]", "plant.theta[0]", "other.x[0]"};
  data.columns.resize(3);
  for (int i = 0; i <= 400; ++i) {
    data.x.push_back(i / 100.0);
    data.columns[0].push_back(i / 100.0);
    data.columns[1].push_back(-i / 100.0);
    data.columns[2].push_back(1.0);
  }
  return data;
}

// 72 events as a saturation makes them: entering and leaving its limit, 36 times over 3.6 s,
// 0.05 s apart; one lone event of another block at 3.9 s.
std::vector<ResultEvent> many_events() {
  std::vector<ResultEvent> events;
  for (int k = 0; k < 72; ++k) events.push_back({0.1 + 0.05 * k, "sat", k % 2, k % 2 ? -1 : 1});
  events.push_back({3.9, "lone", 0, 1});
  return events;
}

// The number of events a marker label stands for: "sat ×12" is 12, "7 events" 7, "lone ↑" 1.
int events_in(const std::string& label) {
  std::smatch m;
  if (std::regex_search(label, m, std::regex("\u00D7([0-9]+)$"))) return std::stoi(m[1]);
  if (std::regex_search(label, m, std::regex("^([0-9]+) events$"))) return std::stoi(m[1]);
  return 1;
}

TEST(SignalPlot, ManyEventsShareFewMarkersThatCountThemAll) {
  const std::vector<ResultEvent> events = many_events();
  const auto markers = sparse_event_markers(events, 4.0);
  EXPECT_LE(markers.size(), static_cast<size_t>(kMaxEventMarkers));
  EXPECT_GE(markers.size(), 2u);  // the lone event 0.25 s after the others is not merged into them
  int counted = 0;
  for (size_t i = 0; i < markers.size(); ++i) {
    counted += events_in(markers[i].second);
    if (i > 0) {
      EXPECT_GT(markers[i].first, markers[i - 1].first);
    }
  }
  EXPECT_EQ(counted, 73);
  EXPECT_DOUBLE_EQ(markers.front().first, 0.1);  // a run is marked at its first event
  EXPECT_EQ(markers.back().second, "lone \u2191");
  EXPECT_DOUBLE_EQ(markers.back().first, 3.9);
}

TEST(SignalPlot, FewEventsFarApartKeepAMarkerEach) {
  const std::vector<ResultEvent> events = {{0.5, "y", 0, 1}, {2.0, "y", 0, -1}, {3.5, "z", 1, 1}};
  const auto markers = sparse_event_markers(events, 4.0);
  ASSERT_EQ(markers.size(), 3u);
  EXPECT_EQ(markers[0].second, "y \u2191");
  EXPECT_EQ(markers[1].second, "y \u2193");
  EXPECT_EQ(markers[2].second, "z \u2191");
}

TEST(SignalPlot, AllEventsDrawsEveryMarker) {
  ResultData data = known_data();
  data.events = many_events();
  SignalPlotOptions options;
  options.signals = {"theta.out"};
  EXPECT_LE(signal_figure(data, options).axes(0).events().size(), static_cast<size_t>(kMaxEventMarkers));
  options.all_events = true;
  EXPECT_EQ(signal_figure(data, options).axes(0).events().size(), 73u);
  options.events = false;
  EXPECT_TRUE(signal_figure(data, options).axes(0).events().empty());
}

TEST(SignalPlot, TheWindowKeepsItsRowsAndEvents) {
  ResultData data = known_data();
  data.events = many_events();
  // Bounds between rows and between events, so that no rounding decides what is in.
  const ResultData window = time_window(data, 1.005, 2.995);
  ASSERT_EQ(window.x.size(), 199u);
  EXPECT_EQ(window.x.front(), 1.01);
  EXPECT_EQ(window.x.back(), 2.99);
  EXPECT_EQ(window.columns[1].front(), -1.01);
  for (const ResultEvent& e : window.events) {
    EXPECT_GE(e.t, 1.005);
    EXPECT_LE(e.t, 2.995);
  }
  EXPECT_EQ(window.events.size(), 39u);  // 0.1 + 0.05 k in [1.005, 2.995]: k = 19 ... 57
  EXPECT_EQ(time_window(data, std::nullopt, 0.505).x.size(), 51u);
  EXPECT_EQ(time_window(data, 3.495, std::nullopt).x.size(), 51u);
  EXPECT_THROW(time_window(data, 2.0, 2.0), UserError);
  EXPECT_THROW(time_window(data, 4.5, 5.0), UserError);
}

TEST(SignalPlot, ABlockOrPortNameSuggestsTheSignalsItMeans) {
  const ResultData data = known_data();
  SignalPlotOptions options;
  options.signals = {"theta"};
  try {
    signal_figure(data, options);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("no signal 'theta' in known.csv (did you mean 'theta.out' or 'plant.theta'?)"),
              std::string::npos)
        << e.what();
  }
  options.signals = {"othr.x"};  // no block or port of that name: the closest spelling
  try {
    signal_figure(data, options);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("(did you mean 'other.x'?)"), std::string::npos) << e.what();
  }
}

}  // namespace signal_plot_test
}  // namespace rigflow::plot
