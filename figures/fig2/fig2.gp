# Fig. 2 of Volkov et al. 2011: f(v_par) at r = 10 R0 for each lambda0 of the sweep, and the source Maxwellian
# f(v) = exp(-v^2)/sqrt(pi) (v in C0 = sqrt(2kT0/m)). Run by scripts/figure in figures/fig2/out/<profile>/ after
# `load 'vars.gp'`; writes fig2.png and fig2.pdf. vdf_r10.dat columns: 1 v_C0, 2 f (sum f dv = 1), 3 count.
vdf(v) = sprintf("lambda@%s/vdf_r10.dat", v)
n_values = words(lambda_values)
colour(i) = word("#1f4e9c #2ca02c #d62728 #ff7f0e #000000 #8c564b #17becf", i)
maxwellian(v) = exp(-v * v) / sqrt(pi)
kn0 = lambda_0_kn0
# A legend entry names its run's Kn0 where the profile runs that value at another Kn0 than the title's.
kn0_of(i) = real(word(lambda_kn0s, i))
label(i) = sprintf("{/Symbol l}_0 = %s", word(lambda_values, i)) . (kn0_of(i) != kn0 && kn0_of(i) == kn0_of(i) ? sprintf(" (Kn_0 = %g)", kn0_of(i)) : "")

set xrange [-3:4]
set xlabel "v_{||} / C_0     (C_0 = (2kT_0/m)^{1/2})"
set key top right spacing 1.1 samplen 2.5
set samples 400

do for [kind in "png pdf"] {
  if (kind eq "png") {
    set terminal pngcairo size 1200, 520 enhanced font "Sans,13" linewidth 1.5
    set output "fig2.png"
  } else {
    set terminal pdfcairo size 7.5in, 3.3in enhanced font "Sans,9" linewidth 1.5
    set output "fig2.pdf"
  }
  set multiplot layout 1, 2 title sprintf("{/:Bold Fig. 2}  distribution of v_{||} at r = 10 R_0, Kn_0 = %g (%s profile)", kn0, profile)
  set ylabel "f(v_{||}) C_0"
  set yrange [0:*]
  plot maxwellian(x) w l dt 2 lw 2 lc rgb "gray40" t "source Maxwellian (T_0)", \
       for [i=1:n_values] vdf(word(lambda_values, i)) u 1:2 w histeps lw 2 lc rgb colour(i) t label(i)
  set logscale y
  set yrange [1e-5:10]
  set format y "10^{%T}"
  set key bottom center
  plot maxwellian(x) w l dt 2 lw 2 lc rgb "gray40" t "source Maxwellian (T_0)", \
       for [i=1:n_values] vdf(word(lambda_values, i)) u 1:($2 > 0 ? $2 : NaN) w histeps lw 2 lc rgb colour(i) t label(i)
  unset logscale y
  set format y "%g"
  unset multiplot
  set output
}
