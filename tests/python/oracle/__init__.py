"""The test oracle of the compiled landing master: the Python master on fmpy
(cosim) and the landing's figures computed from its points in numpy
(figures). Nothing but the tests uses them."""
