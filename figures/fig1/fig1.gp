# Fig. 1 of Volkov et al. 2011: n/n0, Ma, T_par/T0 and T_perp/T_par vs r/R0 for each lambda0 of the sweep,
# with Eq. 1 (isentropic outflow from the sampled sonic state) dashed for lambda0 <= 2. Run by scripts/figure
# in figures/fig1/out/<profile>/ after `load 'vars.gp'`; writes fig1.png and fig1.pdf.
# profile.dat columns: 1 r_R0, 2 n_n0, 3 u_C0, 4 T_T0, 5 Tpar_T0, 6 Tperp_T0, 7 Ma; isentropic_*.dat: r n u T Ma.
run(v) = sprintf("lambda@%s/profile.dat", v)
n_values = words(lambda_values)
colour(i) = word("#1f4e9c #2ca02c #d62728 #9467bd #ff7f0e #000000 #8c564b #17becf", i)
kn0 = lambda_0_kn0
r1 = lambda_0_r1
r_max = lambda_r1_max
# A legend entry names its run's Kn0 and R1 where the profile runs that value at another Kn0 or R1 than the title's.
kn0_of(i) = real(word(lambda_kn0s, i))
r1_of(i) = real(word(lambda_r1s, i))
kn0_note(i) = kn0_of(i) != kn0 && kn0_of(i) == kn0_of(i) ? sprintf("Kn_0 = %g", kn0_of(i)) : ""
r1_note(i) = r1_of(i) != r1 && r1_of(i) == r1_of(i) ? sprintf("R_1 = %g", r1_of(i)) : ""
notes(i) = kn0_note(i) . (strlen(kn0_note(i)) * strlen(r1_note(i)) > 0 ? ", " : "") . r1_note(i)
label(i) = sprintf("{/Symbol l}_0 = %s", word(lambda_values, i)) . (strlen(notes(i)) > 0 ? " (" . notes(i) . ")" : "")
# The first three values of the sweep are 0, 1, 2: the isentropic tables the declaration draws.
iso(i) = sprintf("isentropic_%s.dat", word(lambda_values, i))

set logscale x
set xrange [1:r_max]
set xtics (1, 1.5, 2, 3, 5, 7, 10, 20, 30, 50, 100)
set mxtics 10
set key spacing 1.1 samplen 2.5

do for [kind in "png pdf"] {
  if (kind eq "png") {
    set terminal pngcairo size 1200, 950 enhanced font "Sans,13" linewidth 1.5
    set output "fig1.png"
  } else {
    set terminal pdfcairo size 7.5in, 6in enhanced font "Sans,9" linewidth 1.5
    set output "fig1.pdf"
  }
  set multiplot layout 2, 2 title sprintf("{/:Bold Fig. 1}  profiles at Kn_0 = %g (%s profile; dashed: Eq. 1 from the sampled sonic point)", kn0, profile)
  set xlabel "r / R_0"

  set logscale y
  set format y "10^{%T}"
  set ylabel "n / n_0"
  set yrange [*:2]
  set key bottom left
  plot for [i=1:n_values] run(word(lambda_values, i)) u 1:2 w l lw 2 lc rgb colour(i) t label(i), \
       for [i=1:3] iso(i) u 1:2 w l dt 2 lw 1.5 lc rgb colour(i) notitle
  unset logscale y
  set format y "%g"

  set ylabel "Ma = u / (5kT/3m)^{1/2}"
  set logscale y
  set yrange [1e-3:30]
  set format y "10^{%T}"
  set key bottom right
  plot 1 w l lc rgb "gray60" notitle, \
       for [i=1:n_values] run(word(lambda_values, i)) u 1:($7 > 0 ? $7 : NaN) w l lw 2 lc rgb colour(i) t label(i), \
       for [i=1:3] iso(i) u 1:5 w l dt 2 lw 1.5 lc rgb colour(i) notitle
  unset logscale y
  set format y "%g"

  set ylabel "T_{||} / T_0"
  set yrange [0:1.1]
  set key top right
  plot for [i=1:n_values] run(word(lambda_values, i)) u 1:5 w l lw 2 lc rgb colour(i) t label(i), \
       for [i=1:3] iso(i) u 1:4 w l dt 2 lw 1.5 lc rgb colour(i) notitle

  set ylabel "T_⊥ / T_{||}"
  set yrange [0:1.2]
  set key bottom left
  plot 1 w l lc rgb "gray60" notitle, \
       for [i=1:n_values] run(word(lambda_values, i)) u 1:($6 / $5) w l lw 2 lc rgb colour(i) t label(i)
  unset multiplot
  set output
}
