// SPDX-License-Identifier: Apache-2.0
#include "duet/scenarios/pouring_report.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "duet/error.hpp"
#include "duet/scenarios/plot.hpp"

namespace duet::scen {
namespace {

// Columns: 1 t, 2 phase, 3-5 base x y phi, 6-7 hand x y, 8-10 p_a, 11-13 p_a ref, 14-16 p_r, 17-19 p_r ref,
// 20 e_a, 21 e_r.
const char* kGnuplot = R"(set datafile separator ','
set datafile missing 'nan'
f = dir.'/mobile_pouring.csv'
set terminal pngcairo size 900,800 font 'sans,10'
set output dir.'/fig40_top_view.png'
set title 'Fig. 40 — top view: the base, the absolute position and its reference spot, the person''s hand'
set xlabel 'x (m)'; set ylabel 'y (m)'; set grid; set key outside bottom center horizontal
plot f u 3:4 every ::1 w l lw 2 lc rgb 'black' t 'base', \
     f u 8:9 every ::1 w l lw 2 lc rgb '#1f77b4' t 'absolute position x_a', \
     f u 11:12 every ::1 w l lw 2 dt 2 lc rgb 'magenta' t 'spot (reference)', \
     f u 6:7 every ::1 w l lw 2 lc rgb '#2ca02c' t 'person''s hand (tracked)', \
     f u 3:4:(0.15*cos($5)):(0.15*sin($5)) every 40::1 w vectors lc rgb 'gray' t 'base heading'
unset ylabel
set terminal pngcairo size 1400,800 font 'sans,10'
set output dir.'/fig41_position_responses.png'
set multiplot layout 2,3 title 'Fig. 41 — (a) absolute position, (b) relative position, against their references (dashed); reaching phase'
set key bottom right; unset xlabel
do for [i=0:2] { set title sprintf('p_a %s (m)', i==0?'x':(i==1?'y':'z')); set xlabel 't (s)'; \
  plot f u 1:(column(8+i)) w l lw 2 lc rgb '#1f77b4' t 'measured', f u 1:(column(11+i)) w l lw 2 dt 2 lc rgb 'red' t 'reference' }
do for [i=0:2] { set title sprintf('p_r %s (m)', i==0?'x':(i==1?'y':'z')); set xlabel 't (s)'; \
  plot f u 1:(column(14+i)) w l lw 2 lc rgb '#2ca02c' t 'measured', f u 1:(column(17+i)) w l lw 2 dt 2 lc rgb 'red' t 'reference' }
unset multiplot
set terminal pngcairo size 1000,450 font 'sans,10'
set output dir.'/errors.png'
set title 'Error norms of the phase''s primitives'; set xlabel 't (s)'; set ylabel 'm'; set logscale y
plot f u 1:20 w l lw 2 t 'first primitive', f u 1:21 w l lw 2 t 'second primitive'
)";

void put(std::ofstream& o, double v) {
  if (std::isnan(v)) o << ",nan";
  else o << ',' << v;
}

}  // namespace

std::vector<std::string> write_pouring_report(const std::vector<PouringSample>& samples,
                                              const std::vector<PhaseSummary>& phases, const std::string& dir) {
  make_report_dir(dir);
  const std::string csv = (std::filesystem::path(dir) / "mobile_pouring.csv").string();
  {
    std::ofstream o(csv);
    o.precision(9);
    o << "t,phase,base_x,base_y,base_phi,hand_x,hand_y,pa_x,pa_y,pa_z,pa_ref_x,pa_ref_y,pa_ref_z,pr_x,pr_y,pr_z,"
         "pr_ref_x,pr_ref_y,pr_ref_z,e_a,e_r\n";
    for (const PouringSample& s : samples) {
      o << s.t << ',' << s.phase;
      for (double v : {s.base_x, s.base_y, s.base_phi, s.hand_x, s.hand_y}) put(o, v);
      for (const Eigen::Vector3d* v : {&s.p_a, &s.p_a_ref, &s.p_r, &s.p_r_ref})
        for (int i = 0; i < 3; ++i) put(o, (*v)[i]);
      put(o, s.e_a);
      put(o, s.e_r);
      o << '\n';
    }
    DUET_THROW_UNLESS(Error, o.good(), csv, ": cannot write");
  }
  const std::string pcsv = (std::filesystem::path(dir) / "phases.csv").string();
  {
    std::ofstream o(pcsv);
    o << "phase,start_s,end_s,primitive,final_error\n";
    for (const PhaseSummary& p : phases)
      for (const auto& [name, e] : p.final_errors) o << '"' << p.name << "\"," << p.start_s << ',' << p.end_s << ',' << name << ',' << e << '\n';
    DUET_THROW_UNLESS(Error, o.good(), pcsv, ": cannot write");
  }
  std::vector<std::string> files = {csv, pcsv};
  for (std::string& f : plot_with_gnuplot(dir, "mobile_pouring.gp", kGnuplot,
                                          {"fig40_top_view.png", "fig41_position_responses.png", "errors.png"}))
    files.push_back(std::move(f));
  return files;
}

}  // namespace duet::scen
