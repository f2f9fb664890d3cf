# Tests of the embedded SDP solver (owned by the solver work).
