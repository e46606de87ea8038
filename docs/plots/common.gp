# Shared settings of the RESULTS.md pictures (gnuplot, compression positive).
set terminal pngcairo size 1000,700 enhanced font 'DejaVu Sans,12'
set datafile separator ','
set grid
set key top right
# Reference concrete (MODEL.md 7) and the Popovics/Thorenfeldt target curve
# (Collins & Mitchell 1991, eq. 3-3).
fc = 40.0; ec = 2.2; E0 = 30000.0
n = E0 / (E0 - fc / (ec * 1e-3))
k(x) = x > 1 ? (0.67 + fc / 62.0 > 1 ? 0.67 + fc / 62.0 : 1) : 1
popovics(x) = fc * (x / ec) * n / (n - 1 + (x / ec) ** (n * k(x / ec)))
# Karsan & Jirsa (1969): plastic strain after unloading from the envelope.
kj(x) = 0.145 * x**2 + 0.13 * x
