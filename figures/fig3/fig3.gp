# Fig. 3 of Volkov et al. 2011: Phi/Phi00 (DSMC, +- 1 sigma), the Jeans and modified-Jeans rates at the nominal
# exobase of each run, and the free-molecular (1 + lambda0) exp(-lambda0), vs lambda0; lower panel Phi/Phi_Jeans.
# Run by scripts/figure in figures/fig3/out/<profile>/ after `load 'vars.gp'`; writes fig3.png and fig3.pdf.
# lambda.dat columns: 1 value, 2 lambda0, 3 kn0, 4 r1, 5 phi, 6 phi_err, 7 phi_jeans, 8 phi_mj, 9 r_exo,
# 10 lambda_exo, 11 energy, 12 energy_err, 13 t_transient, 14 t_sampling, 15 wall_s, 16 steady.
stats "lambda.dat" u 2 nooutput
l_max = STATS_max
stats "lambda.dat" u 16 nooutput
unsteady_title = STATS_min == 0 ? "not steady" : ""   # the legend names it only when a run was not steady
kn0 = lambda_0_kn0
# A profile may run some lambda0 at another Kn0 (standard: the transition at 0.01): those points are open.
stats "lambda.dat" u 3 nooutput
kn0_other = STATS_min != kn0 ? STATS_min : STATS_max
at_kn0(y) = $3 == kn0 ? y : NaN
at_other(y) = $3 != kn0 ? y : NaN
r1_other = NaN
if (kn0_other != kn0) { stats "lambda.dat" u (at_other($4)) nooutput; r1_other = STATS_max }
other_title = kn0_other != kn0 ? sprintf("DSMC at Kn_0 = %g, R_1 = %g", kn0_other, r1_other) : ""

set xrange [-0.3:l_max + 0.5]
set key spacing 1.15 samplen 2.5
set arrow 1 from 2, graph 0 to 2, graph 1 nohead dt 3 lw 1.5 lc rgb "gray40" front
set arrow 2 from 2.8, graph 0 to 2.8, graph 1 nohead dt 3 lw 1.5 lc rgb "gray40" front
set samples 300

do for [kind in "png pdf"] {
  if (kind eq "png") {
    set terminal pngcairo size 900, 1000 enhanced font "Sans,14" linewidth 1.5
    set output "fig3.png"
  } else {
    set terminal pdfcairo size 5.5in, 6.1in enhanced font "Sans,10" linewidth 1.5
    set output "fig3.pdf"
  }
  set multiplot layout 2, 1 title sprintf("{/:Bold Fig. 3}  escape rate vs {/Symbol l}_0 at Kn_0 = %g (%s profile)", kn0, profile)
  set size 1, 0.62
  set origin 0, 0.36
  set lmargin 11
  set rmargin 3
  set tmargin 2.5
  set bmargin 0
  set format x ""
  set logscale y
  set format y "10^{%T}"
  set ylabel "{/Symbol F} / {/Symbol F}_{00}"
  set yrange [*:2]
  set key bottom left
  plot (1 + x) * exp(-x) w l dt 3 lw 2 lc rgb "gray30" t "free molecular (1 + {/Symbol l}_0) e^{-{/Symbol l}_0}", \
       "lambda.dat" u 2:7 w lp pt 4 ps 1 lw 1.5 lc rgb "#2ca02c" t "Jeans at the nominal exobase", \
       "" u 2:8 w lp pt 8 ps 1 dt 2 lw 1.5 lc rgb "#ff7f0e" t "modified Jeans (drift u) at the exobase", \
       "" u 2:(at_kn0($5)):6 w yerrorbars pt 7 ps 1.2 lw 1.5 lc rgb "#1f4e9c" t "DSMC {/Symbol F} ± 1 σ", \
       "" u 2:(at_other($5)):6 w yerrorbars pt 6 ps 1.2 lw 1.5 lc rgb "#1f4e9c" t other_title, \
       "" u 2:($16 == 0 ? $5 : NaN) w p pt 6 ps 2.5 lc rgb "red" t unsteady_title
  set size 1, 0.36
  set origin 0, 0
  set tmargin 0
  set bmargin 4
  set format x "%g"
  set xlabel "{/Symbol l}_0 = GMm / (kT_0 R_0)"
  set ylabel "{/Symbol F} / {/Symbol F}_{Jeans}(exobase)"
  set yrange [0.5:3.5]
  set ytics (0.5, 1, 1.5, 2, 3)
  set format y "%g"
  set key top right
  plot 1 w l lc rgb "gray60" notitle, \
       "lambda.dat" u 2:($7 > 0 ? at_kn0($5 / $7) : NaN):($7 > 0 ? $6 / $7 : NaN) w yerrorbars pt 7 ps 1.2 lw 1.5 lc rgb "#1f4e9c" t "DSMC / Jeans ± 1 σ", \
       "" u 2:($7 > 0 ? at_other($5 / $7) : NaN):($7 > 0 ? $6 / $7 : NaN) w yerrorbars pt 6 ps 1.2 lw 1.5 lc rgb "#1f4e9c" notitle, \
       "" u 2:($7 > 0 ? $5 / $7 : NaN) w l lw 1 lc rgb "#1f4e9c" notitle
  unset multiplot
  set ytics autofreq
  set output
}
