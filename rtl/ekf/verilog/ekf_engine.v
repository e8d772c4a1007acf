// EKF engine (issue 5): PREDICT, ADD_LANDMARK and UPDATE over the packed state store, exactly the
// loops and float order of rtl/ekf/engine/ekf_engine.cpp (the C++ model of this RTL).
//
// Structure: a reader walks the op's store reads in order (up to CREDITS words requested and not yet
// consumed) into a response FIFO; a sequencer takes one step per clock (load a word, issue an element,
// or drain) and feeds one pipeline of 3 multipliers and 3 adders:
//   dot   mode: ((p0 + p1) + p2) then C + that, C - that (UPDATE's mean / Sigma) or that + (-0) (PREDICT)
//   chain mode: ((X + p0) + p1) + p2 with X = +0 or a partial sum from the pht RAM
// Results go to the store (write port) or to the pht / K RAMs (3 banks each, one per column).
// The whole sequencer and pipeline advance together (`go`): they freeze while a needed word is not in
// the FIFO or the output write is refused, so the sequence of states is that of an ideal memory.
// No store hazard logic: an op never reads a store word after writing it (see rtl/ekf/README.md).
module ekf_engine #(
    parameter MAX_SIZE = 303
) (
    input  wire         clk,
    input  wire         rst,
    // Command, latched on the clock `start` is high while not busy.
    input  wire         start,
    input  wire [31:0]  cmd_op,
    input  wire [31:0]  cmd_capacity,
    input  wire [31:0]  cmd_size,
    input  wire [31:0]  cmd_slot,
    input  wire [575:0] cmd_m,        // M[r][c] at bits (6r + c) * 32
    input  wire [287:0] cmd_psi_inv,  // Psi^-1[k][b] at bits (3k + b) * 32
    input  wire [95:0]  cmd_nu,
    output reg          busy,
    output reg          error,        // the last command was refused (nothing read or written)
    // Store read requests (word index) and their in-order responses (latency >= 1).
    output wire         rd_valid,
    output wire [31:0]  rd_addr,
    input  wire         rd_ready,
    input  wire         resp_valid,
    input  wire [31:0]  resp_data,
    // Store writes.
    output wire         wr_valid,
    output wire [31:0]  wr_addr,
    output wire [31:0]  wr_data,
    input  wire         wr_ready,
    // This clock the engine waits for its memory beyond what an ideal memory costs.
    output wire         stall
);
    localparam OP_ADD = 2'd1;
    localparam CREDITS = 64;

    // ---------------------------------------------------------------- command checks and latch
    // Remainders of the low 16 bits only: a larger value is refused by its range check anyway.
    wire [15:0] cap_mod3  = cmd_capacity[15:0] % 16'd3;
    wire [15:0] size_mod3 = cmd_size[15:0] % 16'd3;
    wire cap_ok  = cmd_capacity >= 32'd3 && cmd_capacity <= 32'd65535 && cap_mod3 == 16'd0;
    wire size_ok = cmd_size >= 32'd3 && cmd_size <= cmd_capacity && size_mod3 == 16'd0 &&
                   cmd_size <= MAX_SIZE;
    wire add_ok  = cmd_op != 32'd1 || {1'b0, cmd_size} + 33'd3 <= {1'b0, cmd_capacity};
    wire upd_ok  = cmd_op != 32'd2 || (cmd_slot <= 32'd99 && cmd_slot * 32'd3 + 32'd6 <= cmd_size);
    wire cmd_ok  = cmd_op <= 32'd2 && cap_ok && size_ok && add_ok && upd_ok;

    reg [1:0]  op = 2'd0;
    reg [15:0] cap = 16'd3;
    reg [9:0]  n = 10'd3;
    reg [9:0]  slot_col = 10'd3;   // 3 + 3 SLOT
    reg [31:0] m_reg [0:17];
    reg [31:0] psi_reg [0:8];
    reg [31:0] nu_reg [0:2];
    integer ci;
    wire accept_cmd = start && !busy && cmd_ok;

    always @(posedge clk) if (start && !busy && cmd_ok) begin : latch
        op       <= cmd_op[1:0];
        cap      <= cmd_capacity[15:0];
        n        <= cmd_size[9:0];
        slot_col <= cmd_slot[9:0] * 10'd3 + 10'd3;
        for (ci = 0; ci < 18; ci = ci + 1) m_reg[ci] <= cmd_m[ci * 32 +: 32];
        for (ci = 0; ci < 9; ci = ci + 1) psi_reg[ci] <= cmd_psi_inv[ci * 32 +: 32];
        for (ci = 0; ci < 3; ci = ci + 1) nu_reg[ci] <= cmd_nu[ci * 32 +: 32];
    end

    // Word of Sigma(lo, hi), lo <= hi: cap + lo*cap - lo*(lo-1)/2 + (hi - lo).
    function [31:0] sigma_word;
        input [15:0] d;
        input [9:0]  lo;
        input [15:0] hi;
        /* verilator lint_off UNUSEDSIGNAL */  // lo*(lo-1) is even
        reg [19:0] triangle;
        /* verilator lint_on UNUSEDSIGNAL */
        begin
            triangle = {10'd0, lo} * ({10'd0, lo} - 20'd1);
            sigma_word = {16'd0, d} + {6'd0, lo} * {16'd0, d} - {13'd0, triangle[19:1]} + {16'd0, hi} - {22'd0, lo};
        end
    endfunction

    // ---------------------------------------------------------------- reader
    localparam RD_COLS = 3'd0, RD_PHT_A = 3'd1, RD_PHT_B = 3'd2, RD_MEAN = 3'd3, RD_SIGMA = 3'd4;
    reg        r_active = 1'b0;
    reg [2:0]  r_phase = RD_COLS;
    reg [9:0]  r_i = 10'd0;
    reg [9:0]  r_j = 10'd0;
    reg [6:0]  credit_used = 7'd0;   // requested and not yet popped by the sequencer
    wire       pop;                  // the sequencer takes the FIFO head this clock

    // The element this read fetches: Sigma(r_j, r_i) with r_j < 3 (PREDICT / ADD), Sigma(r_i, col)
    // of Sigma H^T's two column triples, mu[r_i], Sigma(r_i, r_j) of the Sigma update.
    reg [9:0] rd_row, rd_col;
    always @* begin
        case (r_phase)
            RD_COLS:  begin rd_row = r_j; rd_col = r_i; end
            RD_PHT_A: begin rd_row = r_i; rd_col = r_j; end
            RD_PHT_B: begin rd_row = r_i; rd_col = slot_col + r_j; end
            default:  begin rd_row = r_i; rd_col = r_j; end
        endcase
    end
    wire [9:0] rd_lo = rd_row < rd_col ? rd_row : rd_col;
    wire [9:0] rd_hi = rd_row < rd_col ? rd_col : rd_row;
    assign rd_valid = busy && r_active && credit_used < CREDITS;
    assign rd_addr  = r_phase == RD_MEAN ? {22'd0, r_i} : sigma_word(cap, rd_lo, {6'd0, rd_hi});
    wire   rd_accept = rd_valid && rd_ready;
    wire   r_last_i  = r_i == n - 10'd1;

    always @(posedge clk) begin
        if (rst) begin
            r_active <= 1'b0;
        end else if (accept_cmd) begin
            r_active <= cmd_op != 32'd0 || cmd_size != 32'd3;  // PREDICT at n = 3 reads nothing
            r_phase  <= cmd_op == 32'd2 ? RD_PHT_A : RD_COLS;
            r_i      <= cmd_op == 32'd0 ? 10'd3 : 10'd0;
            r_j      <= 10'd0;
        end else if (rd_accept) begin
            case (r_phase)
                RD_COLS, RD_PHT_A, RD_PHT_B:
                    if (r_j != 10'd2) r_j <= r_j + 10'd1;
                    else begin
                        r_j <= 10'd0;
                        r_i <= r_last_i ? 10'd0 : r_i + 10'd1;
                        if (r_last_i) begin
                            if (r_phase == RD_COLS) r_active <= 1'b0;
                            r_phase <= r_phase == RD_PHT_A ? RD_PHT_B : RD_MEAN;
                        end
                    end
                RD_MEAN:
                    if (r_last_i) begin
                        r_phase <= RD_SIGMA;
                        r_i <= 10'd0;
                        r_j <= 10'd0;
                    end else r_i <= r_i + 10'd1;
                default:
                    if (r_j != n - 10'd1) r_j <= r_j + 10'd1;
                    else if (r_last_i) r_active <= 1'b0;
                    else begin
                        r_i <= r_i + 10'd1;
                        r_j <= r_i + 10'd1;
                    end
            endcase
        end
    end
    always @(posedge clk) begin
        if (rst || accept_cmd) credit_used <= 7'd0;
        else credit_used <= credit_used + {6'd0, rd_accept} - {6'd0, pop};
    end

    // ---------------------------------------------------------------- response FIFO
    reg [31:0] fifo_mem [0:CREDITS-1];
    reg [5:0]  fifo_wr = 6'd0, fifo_rd = 6'd0;
    reg [6:0]  fifo_count = 7'd0;
    wire [31:0] fifo_head = fifo_mem[fifo_rd];
    always @(posedge clk) begin
        if (resp_valid) fifo_mem[fifo_wr] <= resp_data;
        if (rst || accept_cmd) begin
            fifo_wr <= 6'd0;
            fifo_rd <= 6'd0;
            fifo_count <= 7'd0;
        end else begin
            if (resp_valid) fifo_wr <= fifo_wr + 6'd1;
            if (pop) fifo_rd <= fifo_rd + 6'd1;
            fifo_count <= fifo_count + {6'd0, resp_valid} - {6'd0, pop};
        end
    end

    // ---------------------------------------------------------------- sequencer
    localparam IS_COLS = 4'd0, IS_PHT_A = 4'd1, IS_PHT_B = 4'd2, IS_DRAIN1 = 4'd3, IS_K = 4'd4,
               IS_DRAIN2 = 4'd5, IS_MEAN = 4'd6, IS_SIGMA = 4'd7, IS_DRAIN_END = 4'd8;
    localparam DEST_STORE = 2'd0, DEST_PHT = 2'd1, DEST_K = 2'd2;
    localparam [31:0] NEG_ZERO = 32'h80000000;
    reg [3:0]  i_phase = IS_COLS;
    reg [9:0]  i_i = 10'd0;
    reg [9:0]  i_j = 10'd0;
    reg [2:0]  i_step = 3'd0;
    reg [3:0]  drain = 4'd0;
    reg [31:0] s_reg [0:2];
    reg [1:0]  busy_clocks = 2'd0;   // saturating at 2: the first word cannot arrive earlier

    wire triple_phase = i_phase == IS_COLS || i_phase == IS_PHT_A || i_phase == IS_PHT_B;
    wire need_pop = (triple_phase && i_step < 3'd3) || i_phase == IS_MEAN || i_phase == IS_SIGMA;
    wire issue    = (triple_phase && i_step >= 3'd3) || i_phase == IS_K || i_phase == IS_MEAN ||
                    i_phase == IS_SIGMA;
    wire i_last_i = i_i == n - 10'd1;

    // Pipeline output (declared here for the stall logic).
    wire        out_valid;
    wire [1:0]  out_dest;
    wire [1:0]  out_bank;
    wire [31:0] out_addr;
    wire [31:0] out_data;

    wire pop_blocked   = need_pop && fifo_count == 7'd0;
    wire write_blocked = out_valid && out_dest == DEST_STORE && !wr_ready;
    wire go            = busy && !pop_blocked && !write_blocked;
    assign pop   = go && need_pop;
    assign stall = busy && busy_clocks == 2'd2 && !go;
    assign wr_valid = busy && out_valid && out_dest == DEST_STORE && !pop_blocked;
    assign wr_addr  = out_addr;
    assign wr_data  = out_data;

    always @(posedge clk) begin
        if (rst) begin
            busy <= 1'b0;
            error <= 1'b0;
        end else if (start && !busy) begin
            busy        <= cmd_ok;
            error       <= !cmd_ok;
            busy_clocks <= 2'd0;
            i_i    <= 10'd0;
            i_j    <= 10'd0;
            i_step <= 3'd0;
            drain  <= 4'd0;
            if (cmd_op == 32'd2) i_phase <= IS_PHT_A;
            else if (cmd_op == 32'd0 && cmd_size == 32'd3) i_phase <= IS_DRAIN_END;
            else i_phase <= IS_COLS;
            if (cmd_op == 32'd0) i_i <= 10'd3;
        end else if (busy) begin
            if (busy_clocks != 2'd2) busy_clocks <= busy_clocks + 2'd1;
            if (go) begin
                if (need_pop && triple_phase) s_reg[i_step[1:0]] <= fifo_head;
                case (i_phase)
                    IS_COLS, IS_PHT_A, IS_PHT_B:
                        if (i_step != 3'd5) i_step <= i_step + 3'd1;
                        else begin
                            i_step <= 3'd0;
                            i_i <= i_last_i ? 10'd0 : i_i + 10'd1;
                            if (i_last_i)
                                i_phase <= i_phase == IS_COLS ? IS_DRAIN_END :
                                           i_phase == IS_PHT_A ? IS_PHT_B : IS_DRAIN1;
                        end
                    IS_K:
                        if (i_step != 3'd2) i_step <= i_step + 3'd1;
                        else begin
                            i_step <= 3'd0;
                            i_i <= i_last_i ? 10'd0 : i_i + 10'd1;
                            if (i_last_i) i_phase <= IS_DRAIN2;
                        end
                    IS_MEAN:
                        if (i_last_i) begin
                            i_phase <= IS_SIGMA;
                            i_i <= 10'd0;
                            i_j <= 10'd0;
                        end else i_i <= i_i + 10'd1;
                    IS_SIGMA:
                        if (i_j != n - 10'd1) i_j <= i_j + 10'd1;
                        else if (i_last_i) i_phase <= IS_DRAIN_END;
                        else begin
                            i_i <= i_i + 10'd1;
                            i_j <= i_i + 10'd1;
                        end
                    default: begin  // the drains: the last issued element reaches the output
                        drain <= drain + 4'd1;
                        if (drain == 4'd15) begin
                            if (i_phase == IS_DRAIN1) i_phase <= IS_K;
                            else if (i_phase == IS_DRAIN2) i_phase <= IS_MEAN;
                            else busy <= 1'b0;
                        end
                    end
                endcase
            end
        end
    end

    // ---------------------------------------------------------------- issue (stage 0)
    localparam A_S = 2'd0, A_PHT = 2'd1, A_K = 2'd2;
    // The element's row r (PREDICT, ADD_LANDMARK) or column b (Sigma H^T, K): steps 3..5 of a triple
    // phase give 0..2 as (step + 1) mod 4, K's steps 0..2 directly.
    wire [1:0] el = i_phase == IS_K ? i_step[1:0] : i_step[1:0] + 2'd1;
    reg  [31:0] coef [0:2];
    reg  [31:0] issue_addr;
    reg  [1:0]  issue_dest;
    integer kk;
    always @* begin
        for (kk = 0; kk < 3; kk = kk + 1) begin
            case (i_phase)
                IS_PHT_B: coef[kk] = m_reg[{3'd0, el} * 5'd6 + 5'd3 + kk[4:0]];
                IS_K:     coef[kk] = psi_reg[kk[3:0] * 4'd3 + {2'd0, el}];
                IS_MEAN:  coef[kk] = nu_reg[kk[1:0]];
                default:  coef[kk] = m_reg[{3'd0, el} * 5'd6 + kk[4:0]];
            endcase
        end
        case (i_phase)
            IS_COLS: begin
                issue_dest = DEST_STORE;
                if (op == OP_ADD) issue_addr = sigma_word(cap, i_i, {6'd0, n + {8'd0, el}});
                else              issue_addr = sigma_word(cap, {8'd0, el}, {6'd0, i_i});
            end
            IS_PHT_A, IS_PHT_B: begin issue_dest = DEST_PHT; issue_addr = {22'd0, i_i}; end
            IS_K:               begin issue_dest = DEST_K;   issue_addr = {22'd0, i_i}; end
            IS_MEAN:            begin issue_dest = DEST_STORE; issue_addr = {22'd0, i_i}; end
            default:            begin issue_dest = DEST_STORE; issue_addr = sigma_word(cap, i_i, {6'd0, i_j}); end
        endcase
    end

    reg        st_valid = 1'b0;
    reg        st_chain = 1'b0;
    reg        st_neg = 1'b0;
    reg        st_x_pht = 1'b0;
    reg [1:0]  st_a_src = A_S;
    reg        st_b_pht = 1'b0;
    reg [1:0]  st_lane = 2'd0;
    reg [1:0]  st_dest = DEST_STORE;
    reg [31:0] st_addr = 32'd0;
    reg [31:0] st_c = 32'd0;
    reg [31:0] st_a [0:2];
    reg [31:0] st_b [0:2];
    integer si;
    always @(posedge clk) if (go) begin
        st_valid <= issue;
        st_chain <= i_phase == IS_K || i_phase == IS_PHT_A || i_phase == IS_PHT_B ||
                    (i_phase == IS_COLS && op == OP_ADD);
        st_neg   <= i_phase == IS_SIGMA;
        st_x_pht <= i_phase == IS_PHT_B;
        st_a_src <= i_phase == IS_K ? A_PHT : (i_phase == IS_MEAN || i_phase == IS_SIGMA) ? A_K : A_S;
        st_b_pht <= i_phase == IS_SIGMA;
        st_lane  <= el;
        st_dest  <= issue_dest;
        st_addr  <= issue_addr;
        st_c     <= (i_phase == IS_MEAN || i_phase == IS_SIGMA) ? fifo_head : NEG_ZERO;
        for (si = 0; si < 3; si = si + 1) begin
            st_a[si] <= s_reg[si];
            st_b[si] <= coef[si];
        end
    end

    // ---------------------------------------------------------------- pht and K RAMs
    wire [31:0] pht_q [0:2];
    wire [31:0] k_q [0:2];
    wire [8:0]  pht_raddr = i_phase == IS_SIGMA ? i_j[8:0] : i_i[8:0];
    genvar g;
    generate
        for (g = 0; g < 3; g = g + 1) begin : bank
            ekf_ram #(.AW(9)) pht (
                .clk(clk), .we(go && out_valid && out_dest == DEST_PHT && out_bank == g),
                .waddr(out_addr[8:0]), .wdata(out_data), .re(go), .raddr(pht_raddr), .q(pht_q[g]));
            ekf_ram #(.AW(9)) gain (
                .clk(clk), .we(go && out_valid && out_dest == DEST_K && out_bank == g),
                .waddr(out_addr[8:0]), .wdata(out_data), .re(go), .raddr(i_i[8:0]), .q(k_q[g]));
        end
    endgenerate

    // ---------------------------------------------------------------- datapath
    // Stage 1 operands (combinational from stage 0 and the RAM outputs).
    wire [31:0] mul_a [0:2];
    wire [31:0] mul_b [0:2];
    wire [31:0] prod [0:2];
    generate
        for (g = 0; g < 3; g = g + 1) begin : lanes
            assign mul_a[g] = st_a_src == A_PHT ? pht_q[g] : st_a_src == A_K ? k_q[g] : st_a[g];
            assign mul_b[g] = st_b_pht ? pht_q[g] : st_b[g];
            ekf_fp_mul mul (.clk(clk), .en(go), .a(mul_a[g]), .b(mul_b[g]), .y(prod[g]));
        end
    endgenerate
    wire [31:0] x_operand = st_x_pht ? pht_q[st_lane] : 32'd0;

    // Tag of each element: valid, chain, neg, dest, lane, addr.
    localparam TAG_W = 39;
    wire [TAG_W-1:0] tag_in = {st_valid, st_chain, st_neg, st_dest, st_lane, st_addr};
    reg  [TAG_W-1:0] tag [0:14];
    reg  [31:0] x_delay [0:2];    // X to the first adder (3 clocks: the multiplier)
    reg  [31:0] c_delay [0:10];   // C to the last adder (11 clocks)
    reg  [31:0] p1_delay [0:3];   // p1 to the second adder in chain mode
    reg  [31:0] p2_delay [0:7];   // p2 to the second (dot) or third (chain) adder
    integer di;
    always @(posedge clk) if (go) begin
        tag[0] <= tag_in;
        for (di = 1; di < 15; di = di + 1) tag[di] <= tag[di - 1];
        x_delay[0] <= x_operand;
        for (di = 1; di < 3; di = di + 1) x_delay[di] <= x_delay[di - 1];
        c_delay[0] <= st_c;
        for (di = 1; di < 11; di = di + 1) c_delay[di] <= c_delay[di - 1];
        p1_delay[0] <= prod[1];
        for (di = 1; di < 4; di = di + 1) p1_delay[di] <= p1_delay[di - 1];
        p2_delay[0] <= prod[2];
        for (di = 1; di < 8; di = di + 1) p2_delay[di] <= p2_delay[di - 1];
    end

    // Power-up contents (Verilator and Icarus agree; FPGA registers and RAMs start at zero).
    integer ii;
    initial begin
        for (ii = 0; ii < 18; ii = ii + 1) m_reg[ii] = 32'd0;
        for (ii = 0; ii < 9; ii = ii + 1) psi_reg[ii] = 32'd0;
        for (ii = 0; ii < 3; ii = ii + 1) begin
            nu_reg[ii] = 32'd0;
            s_reg[ii] = 32'd0;
            st_a[ii] = 32'd0;
            st_b[ii] = 32'd0;
        end
        for (ii = 0; ii < CREDITS; ii = ii + 1) fifo_mem[ii] = 32'd0;
        for (ii = 0; ii < 15; ii = ii + 1) tag[ii] = {TAG_W{1'b0}};
        for (ii = 0; ii < 3; ii = ii + 1) x_delay[ii] = 32'd0;
        for (ii = 0; ii < 11; ii = ii + 1) c_delay[ii] = 32'd0;
        for (ii = 0; ii < 4; ii = ii + 1) p1_delay[ii] = 32'd0;
        for (ii = 0; ii < 8; ii = ii + 1) p2_delay[ii] = 32'd0;
    end
    // tag_in is the tag 1 clock after issue, tag[k] 2 + k clocks after: the adders take their inputs
    // 4, 8 and 12 clocks after issue, the write is presented 16 clocks after.
    wire chain_at_a1 = tag[2][TAG_W-2];
    wire chain_at_a2 = tag[6][TAG_W-2];
    wire chain_at_a3 = tag[10][TAG_W-2];
    wire neg_at_a3   = tag[10][TAG_W-3];

    wire [31:0] a1_y, a2_y, a3_y;
    ekf_fp_add add1 (.clk(clk), .en(go), .a(chain_at_a1 ? x_delay[2] : prod[0]),
                     .b(chain_at_a1 ? prod[0] : prod[1]), .y(a1_y));
    ekf_fp_add add2 (.clk(clk), .en(go), .a(a1_y), .b(chain_at_a2 ? p1_delay[3] : p2_delay[3]), .y(a2_y));
    ekf_fp_add add3 (.clk(clk), .en(go), .a({a2_y[31] ^ neg_at_a3, a2_y[30:0]}),
                     .b(chain_at_a3 ? p2_delay[7] : c_delay[10]), .y(a3_y));

    assign out_valid = tag[14][TAG_W-1];
    assign out_dest  = tag[14][35:34];
    assign out_bank  = tag[14][33:32];
    assign out_addr  = tag[14][31:0];
    assign out_data  = a3_y;

endmodule
