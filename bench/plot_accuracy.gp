# Turns bench/accuracy's CSVs into PNGs:
#   gnuplot -e "dir='bench/results'" bench/plot_accuracy.gp
# reads dir/accuracy.csv (and dir/registration.csv when present) and writes
#   dir/post_vs_sigma.png     post RMSE against sigma, no outliers, with the CRLB
#   dir/post_vs_outliers.png  post RMSE against the outlier fraction at sigma_fixed
#   dir/tre_vs_points.png     registration TRE measured and predicted against N
if (!exists("dir")) dir = 'bench/results'
if (!exists("sigma_fixed")) sigma_fixed = 0.5
acc = dir.'/accuracy.csv'
reg = dir.'/registration.csv'
# Rows of one method at one outlier fraction (or one sigma), header skipped.
rows(m, col, v) = sprintf("< awk -F, 'NR>1 && $1==\"%s\" && $%d==%g' %s", m, col, v, acc)

set datafile separator ','
set terminal pngcairo size 1000,700 font ',11' noenhanced
# Ten distinct colours; methods are plotted in the order of their lists.
colours = '#000080 #e6194b #3cb44b #f58231 #911eb4 #42d4f4 #f032e6 #808000 #9a6324 #469990'
do for [i=1:10] { set linetype i lc rgb word(colours, i) lw 2 pt i }
set grid
set key top left

set output dir.'/post_vs_sigma.png'
set title 'Post RMSE against marker noise (no outliers; 6 markers, 12 frames, +-30 deg)'
set xlabel 'marker noise sigma per axis (mm)'
set ylabel 'post RMSE (mm)'
sigma_methods = 'algebraic_first_frame algebraic_averaged sphere ceres_pose_cauchy ceres_joint_trivial ceres_joint_arctan'
plot for [i=1:words(sigma_methods)] rows(word(sigma_methods, i), 3, 0) using 2:6 with linespoints lt i title word(sigma_methods, i), \
     rows('algebraic_first_frame', 3, 0) using 2:8 with lines lw 3 dt 2 lc 'black' title 'Cramer-Rao bound'

set output dir.'/post_vs_outliers.png'
set title sprintf('Post RMSE against slipped frames (5-20 mm), sigma = %g mm', sigma_fixed)
set xlabel 'fraction of frames whose tip slipped'
set logscale y
set key outside right
outlier_methods = 'algebraic_first_frame sphere ceres_pose_huber ceres_pose_cauchy ceres_pose_arctan ceres_joint_trivial ceres_joint_huber ceres_joint_cauchy ceres_joint_arctan'
plot for [i=1:words(outlier_methods)] rows(word(outlier_methods, i), 2, sigma_fixed) using 3:6 with linespoints lt i title word(outlier_methods, i), \
     rows('algebraic_first_frame', 2, sigma_fixed) using 3:8 with lines lw 3 dt 2 lc 'black' title 'bound (inliers known)'
unset logscale y

if (system('test -f '.reg.' && echo 1') eq '1') {
  set output dir.'/tre_vs_points.png'
  set title 'Registration (Horn): measured against Fitzpatrick, target 150 mm from the centroid'
  set xlabel 'number of fiducials N'
  set ylabel 'RMS error (mm)'
  set logscale xy
  set xrange [3:40]
  set key bottom left inside
  regrows(s) = sprintf("< awk -F, 'NR>1 && $1==\"horn\" && $3==%g' %s", s, reg)
  sigmas = '0.1 0.5 1'
  plot for [i=1:3] regrows(word(sigmas, i)+0) using 2:7 with points pt 7 ps 1.5 lc i title 'TRE measured, sigma '.word(sigmas, i), \
       for [i=1:3] regrows(word(sigmas, i)+0) using 2:8 with lines lw 2 lc i title 'TRE predicted', \
       for [i=1:3] regrows(word(sigmas, i)+0) using 2:5 with points pt 4 ps 1.5 lc i title 'FRE measured, sigma '.word(sigmas, i), \
       for [i=1:3] regrows(word(sigmas, i)+0) using 2:6 with lines lw 1 dt 2 lc i title 'FRE predicted'
}
