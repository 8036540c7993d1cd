## Writes GNU Octave's own ode45 next states of problems/hiv-therapy.toml's model, for
## tests/data/ode45_hiv_octave.csv: run from the repository's root as
##   octave -q --no-gui tools/octave/ode45_reference.m > tests/data/ode45_hiv_octave.csv
## Each line: the settings' name, the state (6), the action (2) and Octave's state at the sample
## time, y(end, :) of [t, y] = ode45(...), all as %.17g (exact: 17 digits round-trip a double).
## The right-hand side is the problem file's derivatives, written with the same operations in the
## same order, and its constants are the file's.
1;
function dx = hiv (x, u)
  l1 = 10000; d1 = 0.01; k1 = 8e-7; l2 = 31.98; d2 = 0.01; f = 0.34; k2 = 1e-4; delta = 0.7;
  m1 = 1e-5; m2 = 1e-5; NT = 100; c = 13; rho1 = 1; rho2 = 1; lE = 1; bE = 0.3; Kb = 100;
  dE = 0.25; Kd = 500; deltaE = 0.1;
  T1 = x(1); T2 = x(2); T1s = x(3); T2s = x(4); V = x(5); E = x(6); e1 = u(1); e2 = u(2);
  dx = zeros (6, 1);
  dx(1) = l1 - d1*T1 - (1 - e1)*k1*V*T1;
  dx(2) = l2 - d2*T2 - (1 - f*e1)*k2*V*T2;
  dx(3) = (1 - e1)*k1*V*T1 - delta*T1s - m1*E*T1s;
  dx(4) = (1 - f*e1)*k2*V*T2 - delta*T2s - m2*E*T2s;
  dx(5) = (1 - e2)*NT*delta*(T1s + T2s) - c*V - ((1 - e1)*rho1*k1*T1 + (1 - f*e1)*rho2*k2*T2)*V;
  dx(6) = lE + bE*(T1s + T2s)/(T1s + T2s + Kb)*E - dE*(T1s + T2s)/(T1s + T2s + Kd)*E - deltaE*E;
endfunction

rand ("seed", 7);
lower = [0 0 0 0 0 0];
upper = [1e6 4e3 1e5 1e3 1e6 1e6];
## Two equilibria of the literature (unhealthy, healthy), a grid centre, and random states.
states = [163573 5 11945 46 63919 24;
          967839 621 76 6 415 353108;
          1e4 100 1e3 10 1e3 100];
for i = 1:9
  states(end + 1, :) = lower + rand (1, 6) .* (upper - lower);
endfor
actions = [0 0; 0.7 0; 0 0.3; 0.7 0.3];
Ts = 5;
settings = {"defaults", [0 Ts], odeset();
            "outputs2", linspace(0, Ts, 3), odeset();
            "tuned", [0 Ts], odeset("RelTol", 1e-6, "AbsTol", 1e-9, "MaxStep", 0.2, ...
                                    "InitialStep", 0.01, "NormControl", "on")};
for s = 1:rows (settings)
  for i = 1:rows (states)
    for j = 1:rows (actions)
      x0 = states(i, :)';
      u = actions(j, :);
      [t, y] = ode45 (@(t, x) hiv (x, u), settings{s, 2}, x0, settings{s, 3});
      printf ("%s", settings{s, 1});
      printf (",%.17g", x0', u, y(end, :));
      printf ("\n");
    endfor
  endfor
endfor
