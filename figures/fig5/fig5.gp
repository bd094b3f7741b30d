# Fig. 5 of Volkov et al. 2011: heat flux q/q0 vs r/R0 at lambda0 = 10, and the ratio of the Fourier flux to
# the DSMC flux (the quantity of claims F5.a, F5.b). Run by scripts/figure in figures/fig5/out/<profile>/
# after `load 'vars.gp'` (the numbers of each case's run.json as <case>_<key>); writes fig5.png and fig5.pdf.
r_exo = collisional_r_exo
ratio = "heat_flux_ratio_fourier_over_dsmc"  # the claims quantity the lower panel shows
r_max = collisional_r1

stats "collisional/profile.dat" u 8 nooutput
q_floor = 10**floor(log10(STATS_min > 0 ? STATS_min : 1e-7))

# The collisional DSMC q: every cell of every run faintly (noisy where q is a small difference of large
# moments), and run 1 through the local fits that the Fourier flux and the claims use.
other_runs = collisional_replicas > 1 ? sprintf("for [k=2:%d] sprintf('collisional.%%d/profile.dat', k) u 1:8 w l lw 1 lc rgb '#f2b8b8' notitle,", collisional_replicas) : ""

set logscale xy
set xrange [1:r_max]
set xtics (1, 1.5, 2, 3, 4, 5, 6, 8, 10, 15, 20, 30, 40, 60, 100)
set mxtics 10
set format y "10^{%T}"
set key top right spacing 1.2 samplen 3
set arrow 1 from r_exo, graph 0 to r_exo, graph 1 nohead dt 3 lw 1.5 lc rgb "gray40" front

do for [kind in "png pdf"] {
  if (kind eq "png") {
    set terminal pngcairo size 900, 1050 enhanced font "Sans,14" linewidth 1.5
    set output "fig5.png"
  } else {
    set terminal pdfcairo size 5.5in, 6.4in enhanced font "Sans,10" linewidth 1.5
    set output "fig5.pdf"
  }
  set multiplot layout 2, 1 title sprintf("{/:Bold Fig. 5}  heat flux at {/Symbol l}_0 = %g (%s profile)", collisional_lambda0, profile)

  # Top: q/q0.
  set size 1, 0.64
  set origin 0, 0.34
  set lmargin 11
  set rmargin 3
  set bmargin 0
  set tmargin 2.5
  set format x ""
  set xlabel ""
  set ylabel "q / q_0      (q_0 = n_0 k T_0 (2kT_0/m)^{1/2})"
  set yrange [q_floor:1e-2]
  set label 1 "nominal exobase (l = H)" at r_exo * 1.05, graph 0.06 left textcolor rgb "gray30" front
  plot "collisionless_analytic.dat" u 1:7 w l dt 3 lw 2.5 lc rgb "black" t "free molecular flow (analytic, Kn_0 → ∞)", \
       "collisionless/profile.dat" u 1:8 w p pt 6 ps 0.8 lc rgb "black" t "DSMC, collisionless", \
       @other_runs "collisional/profile.dat" u 1:8 w l lw 1 lc rgb "#e88a8a" t sprintf("DSMC, Kn_0 = %g: cells", collisional_kn0), \
       "fourier.dat" u 1:7 w l dt 2 lw 2.5 lc rgb "#d62728" t "           fits over ±0.5 H", \
       "fourier.dat" u 1:($5 > 0 ? $5 : NaN) w l lw 2 lc rgb "#1f4e9c" t "Fourier -{/Symbol k}(T) dT/dr of the DSMC T(r)"
  unset label 1

  # Bottom: q_Fourier / q_DSMC with its standard error.
  set size 1, 0.34
  set origin 0, 0
  set tmargin 0
  set bmargin 4
  set format x "%g"
  set xlabel "r / R_0"
  set ylabel "q_{Fourier} / q_{DSMC}"
  set yrange [0.3:300]
  set format y "%g"
  set ytics (0.5, 1, 2, 5, 10, 30, 100)
  set key at graph 0.02, graph 0.96 left top reverse Left spacing 1.1
  plot 1 w l lc rgb "gray60" notitle, \
       "+" u 1:(0.9):(1.1) w filledcurves lc rgb "#dddddd" t "±10%", \
       "fourier.dat" u 1:($9 - $10):($9 + $10) w filledcurves lc rgb "#b8c7e6" notitle, \
       "" u 1:9 w l lw 2 lc rgb "#1f4e9c" t "Fourier / DSMC (fits over ±0.5 H, run 1)", \
       "claims.dat" u 3:(strcol(2) eq ratio ? $4 : NaN):5 w yerrorbars pt 7 ps 1.1 lw 1.5 lc rgb "black" \
         t "claims F5.a, F5.b: all runs, ±1 σ", \
       "" u 3:(strcol(2) eq ratio ? $4 * 1.9 : NaN):1 w labels font ",11" notitle
  unset ytics
  set ytics
  set format y "10^{%T}"
  unset multiplot
  set output
}
