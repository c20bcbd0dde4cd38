// The `crawler` kind, the paper's crawling obstacle O1..O8 ("Algorithms comparison"): a chain of
// lattice squares, head first, that each step crawls one square forward or stays.
#include <algorithm>

#include <nlohmann/json.hpp>

#include "core/number_text.h"
#include "core/rng.h"
#include "scenario/spec.h"

namespace dmiasim {
namespace {

nlohmann::json cells_json(const std::vector<Cell>& cells) {
  nlohmann::json out = nlohmann::json::array();
  for (Cell c : cells) out.push_back(nlohmann::json::array({c.x, c.y}));
  return out;
}

}  // namespace

ObstacleKind crawler_kind() {
  ObstacleKind k;
  k.name = "crawler";
  k.body = BodyModel::Cells;
  k.keys = {"crawler"};
  k.read = [](const KindKeys& f, ObstacleSpec& o) {
    const std::string hint = "{cells: [[x, y], ...]}";
    f.require("crawler", hint);
    const auto c = f.map("crawler", {"cells", "move_probability", "moves_per_s"}, hint);
    CrawlerSpec& s = o.crawler;
    c->require("cells", "[[x, y], ...] (head first)");
    s.cells = c->chain("cells");
    if (c->has("move_probability") && c->has("moves_per_s")) {
      c->fail_key("moves_per_s", "is given next to move_probability",
                  "give one pace: move_probability (per step) or moves_per_s (per second)");
    }
    if (c->has("move_probability")) s.move_probability = c->number("move_probability", key_range::probability());
    if (c->has("moves_per_s")) {
      // The pace per second: the chance per step follows dt_s, so the speed does not.
      const double dt_s = f.scenario().dt_s;
      const double max_per_s = 1.0 / dt_s;
      s.moves_per_s = c->number("moves_per_s", key_range::non_negative());
      if (s.moves_per_s * dt_s > 1.0 + 1e-9) {  // a rounding hair over one square per step is one
        c->fail_value("moves_per_s",
                      key_number_text(s.moves_per_s) + " squares per second is more than one square per step of dt_s " +
                          key_number_text(dt_s) + " s",
                      "a crawler moves at most one square per step: at most " + shortest_number(max_per_s) +
                          " per second here (or a smaller dt_s)");
      }
      s.move_probability = std::min(1.0, s.moves_per_s * dt_s);
    }
  };
  // The pace as the scenario gave it: per second (moves_per_s) or per step (move_probability).
  k.write = [](const ObstacleSpec& o, nlohmann::json& out) {
    if (o.crawler.moves_per_s > 0.0) {
      out["crawler"] = {{"cells", cells_json(o.crawler.cells)}, {"moves_per_s", o.crawler.moves_per_s}};
    } else {
      out["crawler"] = {{"cells", cells_json(o.crawler.cells)}, {"move_probability", o.crawler.move_probability}};
    }
  };
  k.cells = [](const ObstacleSpec& o) -> const std::vector<Cell>& { return o.crawler.cells; };
  k.cells_key = "crawler.cells";
  // Crawls forward a square with probability move_probability, to a random open side of the head
  // (the tail cell is vacated this very step, so the head may enter it); else it stays.
  k.crawl = [](const ObstacleSpec& o, std::vector<Cell>& cells, const CellGrid& grid, Rng& rng) {
    if (!rng.bernoulli(o.crawler.move_probability)) return;
    const Cell head = cells.front();
    Cell options[4];
    int n_options = 0;
    for (int d = 0; d < 8; d += 2) {  // +x, +y, -x, -y
      const Cell c{head.x + kDirX[d], head.y + kDirY[d]};
      if (!grid.open(c)) continue;
      if (std::find(cells.begin(), cells.end() - 1, c) != cells.end() - 1) continue;
      options[n_options++] = c;
    }
    if (n_options == 0) return;
    const Cell next = options[rng.uniform_int(0, n_options - 1)];
    cells.pop_back();
    cells.insert(cells.begin(), next);
  };
  k.colour = {140, 85, 30, 255};
  return k;
}

}  // namespace dmiasim
