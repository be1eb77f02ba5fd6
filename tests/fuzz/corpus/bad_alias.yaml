a: &x [1, *x]
bodies: {b: {<<: *x}}
