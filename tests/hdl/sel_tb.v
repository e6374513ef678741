// sel_tb: Icarus random test bench for the gapps selectors. Drives
// gapps_sel_linear and gapps_sel_log with the same inputs and compares both
// against a behavioural reference (a loop from the last pair to the first).
// Set N, W, ITER with -P sel_tb.N=... ; prints "PASS ..." or "FAIL ...".
`default_nettype none

module sel_tb;
    parameter N = 4;
    parameter W = 8;
    parameter ITER = 20000;

    reg  [N-1:0]   valid;
    reg  [N*W-1:0] data;
    reg  [W-1:0]   dflt;
    wire           any_lin, any_log;
    wire [W-1:0]   out_lin, out_log;
    reg            any_ref;
    reg  [W-1:0]   out_ref;

    gapps_sel_linear #(.N(N), .W(W)) u_lin (.valid(valid), .data(data), .dflt(dflt),
                                            .any(any_lin), .out(out_lin));
    gapps_sel_log    #(.N(N), .W(W)) u_log (.valid(valid), .data(data), .dflt(dflt),
                                            .any(any_log), .out(out_log));

    integer i, k, errors, mode;

    always @* begin : ref_model
        integer r;
        any_ref = 1'b0;
        out_ref = dflt;
        for (r = N - 1; r >= 0; r = r - 1)
            if (valid[r]) begin
                any_ref = 1'b1;
                out_ref = data[r*W +: W];
            end
    end

    task check;
        begin
            #1;
            if (any_lin !== any_ref || out_lin !== out_ref ||
                any_log !== any_ref || out_log !== out_ref) begin
                errors = errors + 1;
                if (errors <= 5)
                    $display("FAIL N=%0d W=%0d valid=%b: ref %b/%h linear %b/%h log %b/%h",
                             N, W, valid, any_ref, out_ref, any_lin, out_lin,
                             any_log, out_log);
            end
        end
    endtask

    initial begin
        errors = 0;
        // directed: no valid pair, then each single valid pair
        for (k = 0; k < N*W; k = k + 1) data[k] = $random;
        dflt = $random;
        valid = {N{1'b0}};
        check;
        for (i = 0; i < N; i = i + 1) begin
            valid = {N{1'b0}};
            valid[i] = 1'b1;
            check;
        end
        // random: dense, sparse (about one valid bit in N) and empty valid vectors
        for (i = 0; i < ITER; i = i + 1) begin
            for (k = 0; k < N*W; k = k + 1) data[k] = $random;
            dflt = $random;
            mode = i % 4;
            for (k = 0; k < N; k = k + 1)
                case (mode)
                    0: valid[k] = $random;
                    1, 2: valid[k] = ($unsigned($random) % N) == 0;
                    default: valid[k] = ($unsigned($random) % (4*N)) == 0;
                endcase
            check;
        end
        if (errors == 0) $display("PASS N=%0d W=%0d vectors=%0d", N, W, ITER + N + 1);
        else             $display("FAIL N=%0d W=%0d errors=%0d", N, W, errors);
        $finish;
    end
endmodule

`default_nettype wire
