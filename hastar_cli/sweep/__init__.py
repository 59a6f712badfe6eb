"""``hastar sweep``: one scenario planned from many start poses."""
