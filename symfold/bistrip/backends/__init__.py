"""The solver back ends of the bistrip collocation system, one module each, all on ``symfold.bistrip.equations``.

* ``ipopt``: the collocation equations as an NLP with a zero objective (CasADi ``nlpsol``);
* ``newton``: damped Newton on the same square system;
* ``fatrop``: the same equations in stage order for CasADi's structure-exploiting ``fatrop``.

Each returns (w, iterations, status) from an initial point w0, the parameters p and the lower bounds of w;
``symfold.bistrip.transcription.solve_problem`` tries them in the order a method names.
"""
