# Plots bench/scenarios' CSV:
#   gnuplot -e "dir='bench/results'" bench/plot_scenarios.gp
# reads dir/scenarios.csv and writes
#   dir/scenario_coverage.png  95% coverage of the post (honest and iid) and
#                              of the tip (total and within-recording) per
#                              scenario, for ciscal's methods
#   dir/scenario_rmse.png      post RMSE / the oracle's (the default's weighted
#                              model on the true inliers), per scenario and method
if (!exists("dir")) dir = 'bench/results'
csv = dir.'/scenarios.csv'
rows(m) = sprintf("< awk -F, 'NR>1 && $2==\"%s\"' %s", m, csv)

set datafile separator ','
set terminal pngcairo size 1100,650 font ',11' noenhanced
set style data histogram
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set boxwidth 0.9
set grid ytics
set xtics rotate by -20

set output dir.'/scenario_coverage.png'
set title 'How often the 95% region holds the truth (robust default on poses)'
set ylabel 'coverage (%)'
set yrange [0:105]
set key outside right
plot rows('robust_pose') using (100*$8):xtic(1) title 'post, honest (total)' lc rgb '#3cb44b', \
     '' using (100*$9) title 'post, independent-noise' lc rgb '#e6194b', \
     '' using (100*$10) title 'tip, total' lc rgb '#000080', \
     '' using (100*$11) title 'tip, within-recording' lc rgb '#42d4f4', \
     95 with lines lw 2 dt 2 lc 'black' title '95%'

set output dir.'/scenario_rmse.png'
set title "Post RMSE relative to the oracle (the default's weighted model, least squares on the true inliers)"
set ylabel 'post RMSE / oracle'
set logscale y
set yrange [0.5:1000]
methods = 'sksurgery_ransac plus_rule sksurgery_sphere algebraic oracle_algebraic robust_pose'
colours = '#e6194b #f58231 #911eb4 #808000 #a9a9a9 #3cb44b'
plot for [i=1:words(methods)] rows(word(methods, i)) using 7:xtic(1) title word(methods, i) lc rgb word(colours, i)
